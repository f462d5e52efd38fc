# expect 4:3 unknown key 'widht' in render (did you mean 'width'?); expected one of: width, height
render:
  width: 8
  widht: 8
object: {sphere: {}}
