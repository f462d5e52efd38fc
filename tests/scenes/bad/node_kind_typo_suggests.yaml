# expect 2:9 mix (did you mean 'sphere'?)
object: {sphre: {radius: 1}}
