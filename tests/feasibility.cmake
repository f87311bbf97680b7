# Tests of the feasibility module (issue 3).
qpath_test(test_vehicle_yaml test_vehicle_yaml.cpp)
qpath_test(test_design_velocity test_design_velocity.cpp)
