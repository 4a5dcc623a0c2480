scenario { name = "escape", dt = 0.001, duration = 1 }
tissue "t" { mesh = "/etc/passwd", material = "liver" }
tissue "u" { mesh = "../../../../etc/passwd", material = "liver" }
