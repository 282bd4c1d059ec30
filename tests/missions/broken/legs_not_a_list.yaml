# expect: key=legs line=4
cfplan: 1
start: {position: [0, 0, 0.5]}
legs: {id: o}
