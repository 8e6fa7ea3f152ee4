conchrc_graph: 1
name: bad
graphs:
  - name: g1
    nodes: [a, b]
    arcs:
      - name: h
        children:
          - a
          - q
        parent: b
