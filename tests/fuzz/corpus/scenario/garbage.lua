scenario { name = 1, dt = "x", duration = -1 } tissue "t" { grid = { nx = 1e300 } } region "r" {} on_tick(5)
