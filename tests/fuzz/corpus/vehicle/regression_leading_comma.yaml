,omma~ds:
 ­  straight:nul {len‰thands:
 ­  st:_m -5}
