#include "planning/dot.h"

#include <sstream>

namespace conchrc::planning {

namespace {

std::string Escape(std::string_view text) {
  std::string out;
  for (char c : text) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out;
}

std::string Number(double value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

}  // namespace

std::string ToDot(const Engine& engine) {
  const Model& m = engine.model();
  std::ostringstream out;
  out << "digraph \"" << Escape(m.name()) << "\" {\n  rankdir=BT;\n  compound=true;\n"
      << "  node [fontname=\"Helvetica\", fontsize=10];\n";
  for (GraphId g = 0; g < static_cast<GraphId>(m.graphs().size()); ++g) {
    const Graph& graph = m.graph(g);
    out << "  subgraph \"cluster_" << g << "\" {\n    label=\"" << Escape(graph.name) << " ("
        << ToString(engine.status(g)) << ", cost " << engine.remaining_cost(graph.root) << ")\";\n";
    for (NodeId n = graph.first_node; n < graph.end_node; ++n) {
      const Node& node = m.node(n);
      out << "    n" << n << " [label=\"" << Escape(node.name);
      if (node.cost != 0) out << "\\n" << node.cost;
      out << '"';
      if (n == graph.root) out << ", peripheries=2";
      if (engine.met(n)) {
        out << ", style=filled, fillcolor=\"#9be59b\"";
      } else if (engine.feasible(n)) {
        out << ", style=filled, fillcolor=\"#ffe680\"";
      }
      if (node.entangled) out << ", color=red";
      out << "];\n";
    }
    for (ArcId a = graph.first_arc; a < graph.end_arc; ++a) {
      const Arc& arc = m.arc(a);
      std::string colour = "black", style = "solid";
      if (engine.solved(a)) {
        colour = "\"#2e8b2e\"";
      } else if (engine.arc_feasible(a)) {
        colour = "orange";
      } else if (engine.disabled(a)) {
        colour = "grey";
        style = "dashed";
      }
      const bool best = !engine.met(arc.parent) && engine.best_arc(arc.parent) == a;
      if (best) style = style == "dashed" ? style : "bold";
      out << "    a" << a << " [shape=box, fontsize=8, height=0.2, label=\"" << Escape(arc.name)
          << (arc.cost != 0 ? " (" + Number(arc.cost) + ")" : "") << "\", color=" << colour
          << ", style=" << style << "];\n";
      for (NodeId c : arc.children)
        out << "    n" << c << " -> a" << a << " [arrowhead=none, color=" << colour
            << ", style=" << style << "];\n";
      out << "    a" << a << " -> n" << arc.parent << " [color=" << colour << ", style=" << style
          << "];\n";
    }
    out << "  }\n";
  }
  for (NodeId n = 0; n < static_cast<NodeId>(m.nodes().size()); ++n) {
    const Node& node = m.node(n);
    if (node.mirror_of == kNone) continue;
    out << "  n" << node.mirror_of << " -> n" << n
        << (node.entangled ? " [color=red, style=dashed, constraint=false];\n"
                           : " [color=blue, style=dotted, constraint=false];\n");
  }
  for (ArcId a = 0; a < static_cast<ArcId>(m.arcs().size()); ++a) {
    const Arc& arc = m.arc(a);
    if (arc.lower == kNone) continue;
    out << "  a" << a << " -> n" << m.graph(arc.lower).root
        << " [color=blue, style=dotted, dir=back, label=\"refines\", fontsize=8];\n";
  }
  out << "}\n";
  return out.str();
}

}  // namespace conchrc::planning
