# expect 4:29 unknown key 'angel' in object.rotate (did you mean 'angle'?); expected one of: axis, angle
object:
  box: {}
  rotate: {axis: [0, 0, 1], angel: 90}
