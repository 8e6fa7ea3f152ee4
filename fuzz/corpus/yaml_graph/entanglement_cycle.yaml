conchrc_graph: 1
name: bad
graphs:
  - name: g1
    nodes: [{name: a, entangled: g2/y}, b]
    arcs:
      - {name: h, children: [a], parent: b}
  - name: g2
    nodes: [{name: x, entangled: g1/b}, y]
    arcs:
      - {name: h, children: [x], parent: y}
