# expect 4:34 the file expands to more than 1,000,000 values (every use of a YAML alias counts
object:
  union:
    - &a0 {union: [{sphere: {}}, {sphere: {}}]}
    - &a1 {union: [*a0, *a0, *a0, *a0, *a0, *a0, *a0, *a0, *a0, *a0]}
    - &a2 {union: [*a1, *a1, *a1, *a1, *a1, *a1, *a1, *a1, *a1, *a1]}
    - &a3 {union: [*a2, *a2, *a2, *a2, *a2, *a2, *a2, *a2, *a2, *a2]}
    - &a4 {union: [*a3, *a3, *a3, *a3, *a3, *a3, *a3, *a3, *a3, *a3]}
    - &a5 {union: [*a4, *a4, *a4, *a4, *a4, *a4, *a4, *a4, *a4, *a4]}
