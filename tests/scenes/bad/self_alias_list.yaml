# expect 2:20 the file nests lists and maps more than 256 levels deep (or uses a YAML alias inside the list or map it names)
object: &a {union: [*a]}
