-- issue 14 class 2: the budget error reaches an xpcall message handler that loops
xpcall(function() while true do end end, function(e) while true do end end)
