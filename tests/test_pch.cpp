// The translation unit that builds the test programs' precompiled header (tests/CMakeLists.txt);
// it has nothing of its own.
