# Test vehicle of the feasibil# The Hummingbird airframe with a ity tests (assumed values, trfnoo m the race track at up ttrong, low-drag
,# aerf tha/vere ft