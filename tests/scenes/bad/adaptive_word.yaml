# expect 4:13 render.adaptive: expected true, false, a noise target (a number from 0 to 1)
render:
  spp: 64
  adaptive: on
object: {sphere: {}}
