conchrc_graph: 1
name: bad
agents: [{name: robot}]
graphs:
  - name: g1
    nodes: [a, b]
    arcs:
      - name: h
        children: [a]
        parent: b
        actions:
          - {name: go, agents: [robat]}
