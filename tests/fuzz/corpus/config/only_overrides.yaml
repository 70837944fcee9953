#--set
new.key={a: 1, b: [x, y]}
out=
