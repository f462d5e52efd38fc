# expect 3:1 the file holds one YAML document, but a second one starts here
object: {sphere: {}}
---
object: {box: {}}
