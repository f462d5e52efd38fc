# expect 2:9 subtraction (did you mean 'sphere'?)
object: {sphre: {radius: 1}}
