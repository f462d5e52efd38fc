# expect 2:10 unknown key 'fvo' in camera (did you mean 'fov'?)
camera: {fvo: 30}
object: {sphere: {}}
