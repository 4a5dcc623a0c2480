local mt = getmetatable("")
if mt then mt.__index = function() while true do end end end
string.rep = nil
return ("x"):rep(3)
