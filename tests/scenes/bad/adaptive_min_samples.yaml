# expect 5:18 render.adaptive.min_samples: expected a power of two
render:
  spp: 64
  adaptive:
    min_samples: 24
object: {sphere: {}}
