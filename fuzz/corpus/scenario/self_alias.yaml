name: x
l: &a [1, *a]
m: &m {a: {b: *m}}
