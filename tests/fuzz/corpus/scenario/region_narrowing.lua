scenario { name = "narrow", dt = 0.001, duration = 1 }
tissue "t" { grid = { nx = 3, ny = 3 }, material = "liver" }
region "r" { tissue = "t", nodes = { 4294967297, 2147483649, 0, -1, 1.5 } }
