# expect 2:34 unknown key 'iteratons' in object.menger (did you mean 'iterations'?)
object: {menger: {iterations: 2, iteratons: 3}}
