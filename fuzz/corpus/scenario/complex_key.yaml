name: x
v:
  ? [a, b]
  : 1
