# expect: key= line=2
- just
- a list

