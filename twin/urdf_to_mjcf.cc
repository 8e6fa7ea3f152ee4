#include "twin/urdf_to_mjcf.h"

#include <console_bridge/console.h>
#include <urdf_model/model.h>
#include <urdf_parser/urdf_parser.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <mutex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace conchrc::twin {
namespace {

// urdfdom reports parse errors through console_bridge (to stderr by default). Capture them so the
// error message names what went wrong, and keep the user's terminal clean.
class CapturingOutputHandler : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char* /*filename*/,
           int /*line*/) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_WARN) {
      if (!messages.empty()) messages += "; ";
      messages += text;
    }
  }
  std::string messages;
};

urdf::ModelInterfaceSharedPtr ParseCapturingErrors(const std::string& xml, std::string* errors) {
  static std::mutex mutex;  // console_bridge's handler is process-wide
  std::lock_guard lock(mutex);
  CapturingOutputHandler handler;
  console_bridge::useOutputHandler(&handler);
  urdf::ModelInterfaceSharedPtr model;
  try {
    model = urdf::parseURDF(xml);
  } catch (const std::exception& error) {
    handler.messages += error.what();
  }
  console_bridge::restorePreviousOutputHandler();
  *errors = handler.messages;
  return model;
}

Eigen::Isometry3d ToIsometry(const urdf::Pose& pose) {
  Eigen::Isometry3d transform = Eigen::Isometry3d::Identity();
  transform.linear() =
      Eigen::Quaterniond(pose.rotation.w, pose.rotation.x, pose.rotation.y, pose.rotation.z)
          .normalized()
          .toRotationMatrix();
  transform.translation() = Eigen::Vector3d(pose.position.x, pose.position.y, pose.position.z);
  return transform;
}

std::string Vec(const Eigen::Vector3d& v) { return FormatNumbers({v.x(), v.y(), v.z()}); }

std::string Quat(const Eigen::Matrix3d& rotation) {
  const Eigen::Quaterniond q(rotation);
  return FormatNumbers({q.w(), q.x(), q.y(), q.z()});
}

bool HasGeometry(const urdf::Link& link) {
  return !link.visual_array.empty() || !link.collision_array.empty() || link.visual ||
         link.collision;
}

// A link that exists only to chain joints: MuJoCo cannot give it a body of its own.
bool IsVirtual(const urdf::Link& link) {
  return !link.inertial && !HasGeometry(link) && link.child_joints.size() == 1 &&
         link.child_joints[0]->type != urdf::Joint::FIXED;
}

struct PendingJoint {
  urdf::JointConstSharedPtr joint;
  // Pose of the joint frame (where the URDF puts the joint) in the frame of the body that will
  // finally carry it.
  Eigen::Isometry3d in_body = Eigen::Isometry3d::Identity();
};

struct GeomSpec {
  std::string type;
  std::string size;
  Eigen::Isometry3d pose;
  bool operator==(const GeomSpec& other) const {
    return type == other.type && size == other.size && pose.isApprox(other.pose, 1e-9);
  }
};

class Converter {
 public:
  Converter(const urdf::ModelInterface& model, std::string source,
            const UrdfConversionOptions& options)
      : model_(model), source_(std::move(source)), options_(options) {}

  ConvertedRobot Run() {
    result_.name = model_.getName();
    const urdf::LinkConstSharedPtr root = model_.getRoot();
    if (!root) Fail("the robot has no root link");
    Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
    base.translation() = options_.base_position;
    base.linear() = Eigen::AngleAxisd(options_.base_yaw, Eigen::Vector3d::UnitZ()).matrix();
    std::ostringstream body;
    EmitBody(*root, base, {}, "", body, 2);
    result_.body_xml = body.str();
    return std::move(result_);
  }

 private:
  [[noreturn]] void Fail(const std::string& what) const { throw UrdfError(source_ + ": " + what); }

  GeomSpec ToGeom(const urdf::Geometry& geometry, const urdf::Pose& origin,
                  const std::string& link) const {
    GeomSpec spec;
    spec.pose = ToIsometry(origin);
    switch (geometry.type) {
      case urdf::Geometry::SPHERE: {
        const auto& sphere = dynamic_cast<const urdf::Sphere&>(geometry);
        spec.type = "sphere";
        spec.size = FormatNumbers({sphere.radius});
        break;
      }
      case urdf::Geometry::BOX: {
        const auto& box = dynamic_cast<const urdf::Box&>(geometry);
        spec.type = "box";
        spec.size = FormatNumbers({box.dim.x / 2, box.dim.y / 2, box.dim.z / 2});
        break;
      }
      case urdf::Geometry::CYLINDER: {
        const auto& cylinder = dynamic_cast<const urdf::Cylinder&>(geometry);
        spec.type = "cylinder";
        spec.size = FormatNumbers({cylinder.radius, cylinder.length / 2});
        break;
      }
      default:
        Fail("link '" + link + "' uses a mesh; the twin supports primitive geometry only " +
             "(box, cylinder, sphere)");
    }
    return spec;
  }

  void EmitGeoms(const urdf::Link& link, std::ostream& out, const std::string& indent) const {
    std::vector<GeomSpec> visuals;
    std::vector<std::string> colours;
    for (const auto& visual : link.visual_array) {
      if (!visual || !visual->geometry) continue;
      visuals.push_back(ToGeom(*visual->geometry, visual->origin, link.name));
      const urdf::Color colour =
          visual->material ? visual->material->color : urdf::Color();  // default: 0 0 0 0
      colours.push_back(visual->material ? FormatNumbers({colour.r, colour.g, colour.b, colour.a})
                                         : std::string("0.5 0.5 0.5 1"));
    }
    std::vector<bool> visual_used(visuals.size(), false);
    for (const auto& collision : link.collision_array) {
      if (!collision || !collision->geometry) continue;
      const GeomSpec spec = ToGeom(*collision->geometry, collision->origin, link.name);
      std::string rgba = "0.5 0.5 0.5 1";
      // A collision geom identical to a visual one is drawn with its colour: one geom, not two.
      for (std::size_t i = 0; i < visuals.size(); ++i) {
        if (!visual_used[i] && visuals[i] == spec) {
          visual_used[i] = true;
          rgba = colours[i];
          break;
        }
      }
      out << indent << "<geom type=\"" << spec.type << "\" size=\"" << spec.size << "\" pos=\""
          << Vec(spec.pose.translation()) << "\" quat=\"" << Quat(spec.pose.linear())
          << "\" rgba=\"" << rgba << "\" contype=\"" << options_.contype << "\" conaffinity=\""
          << options_.conaffinity << "\" group=\"0\"/>\n";
    }
    for (std::size_t i = 0; i < visuals.size(); ++i) {
      if (visual_used[i]) continue;
      const GeomSpec& spec = visuals[i];
      out << indent << "<geom type=\"" << spec.type << "\" size=\"" << spec.size << "\" pos=\""
          << Vec(spec.pose.translation()) << "\" quat=\"" << Quat(spec.pose.linear())
          << "\" rgba=\"" << colours[i]
          << "\" contype=\"0\" conaffinity=\"0\" group=\"1\" mass=\"0\"/>\n";
    }
  }

  void EmitJoint(const PendingJoint& pending, std::ostream& out, const std::string& indent) {
    const urdf::Joint& joint = *pending.joint;
    ConvertedJoint info;
    info.name = options_.prefix + joint.name;
    Eigen::Vector3d axis(joint.axis.x, joint.axis.y, joint.axis.z);
    if (axis.norm() < 1e-9) Fail("joint '" + joint.name + "' has a zero axis");
    axis = pending.in_body.linear() * axis.normalized();
    std::string type;
    switch (joint.type) {
      case urdf::Joint::REVOLUTE:
        type = "hinge";
        info.limited = true;
        break;
      case urdf::Joint::CONTINUOUS:
        type = "hinge";
        break;
      case urdf::Joint::PRISMATIC:
        type = "slide";
        info.prismatic = true;
        info.limited = true;
        break;
      default:
        Fail("joint '" + joint.name + "' is floating or planar; model it as slide and hinge " +
             "joints through virtual links");
    }
    if (info.limited) {
      if (!joint.limits) Fail("joint '" + joint.name + "' needs a <limit> with lower and upper");
      info.lower = joint.limits->lower;
      info.upper = joint.limits->upper;
      if (!(info.lower < info.upper)) {
        Fail("joint '" + joint.name + "': limit lower must be below upper");
      }
    }
    if (joint.limits) {
      info.effort = joint.limits->effort;
      info.velocity = joint.limits->velocity;
    }
    if (joint.dynamics) info.damping = joint.dynamics->damping;
    out << indent << "<joint name=\"" << info.name << "\" type=\"" << type << "\" pos=\""
        << Vec(pending.in_body.translation()) << "\" axis=\"" << Vec(axis) << "\"";
    if (info.limited) {
      out << " limited=\"true\" range=\"" << FormatNumbers({info.lower, info.upper}) << "\"";
    } else {
      out << " limited=\"false\"";
    }
    out << " damping=\"" << FormatNumbers({info.damping}) << "\" armature=\""
        << FormatNumbers({options_.armature}) << "\"/>\n";
    result_.joints.push_back(info);
  }

  // Emits `link` as a body at `pose` (relative to the MJCF parent), carrying `joints`.
  void EmitBody(const urdf::Link& link, const Eigen::Isometry3d& pose,
                const std::vector<PendingJoint>& joints, const std::string& parent_body,
                std::ostream& out, int depth) {
    const std::string indent(static_cast<std::size_t>(depth) * 2, ' ');
    const std::string name = options_.prefix + link.name;
    if (!names_.insert(name).second) Fail("duplicate link name '" + link.name + "'");
    result_.bodies.push_back(name);
    out << indent << "<body name=\"" << name << "\" pos=\"" << Vec(pose.translation())
        << "\" quat=\"" << Quat(pose.linear()) << "\">\n";
    const std::string inner = indent + "  ";
    if (link.inertial) {
      const urdf::Inertial& inertial = *link.inertial;
      if (!(inertial.mass > 0)) Fail("link '" + link.name + "' has a non-positive mass");
      const Eigen::Isometry3d frame = ToIsometry(inertial.origin);
      Eigen::Matrix3d inertia;
      inertia << inertial.ixx, inertial.ixy, inertial.ixz, inertial.ixy, inertial.iyy, inertial.iyz,
          inertial.ixz, inertial.iyz, inertial.izz;
      const Eigen::Matrix3d in_body = frame.linear() * inertia * frame.linear().transpose();
      out << inner << "<inertial pos=\"" << Vec(frame.translation()) << "\" mass=\""
          << FormatNumbers({inertial.mass}) << "\" fullinertia=\""
          << FormatNumbers({in_body(0, 0), in_body(1, 1), in_body(2, 2), in_body(0, 1),
                            in_body(0, 2), in_body(1, 2)})
          << "\"/>\n";
      result_.total_mass += inertial.mass;
    }
    for (const PendingJoint& joint : joints) EmitJoint(joint, out, inner);
    EmitGeoms(link, out, inner);
    if (const auto extra = options_.body_extras.find(link.name);
        extra != options_.body_extras.end()) {
      out << extra->second;
    }
    if (!parent_body.empty()) {
      result_.contact_xml +=
          "    <exclude body1=\"" + parent_body + "\" body2=\"" + name + "\"/>\n";
    }
    for (const auto& child_joint : link.child_joints) {
      DescendThrough(child_joint, name, out, depth + 1);
    }
    out << indent << "</body>\n";
  }

  void DescendThrough(const urdf::JointConstSharedPtr& first_joint, const std::string& parent_body,
                      std::ostream& out, int depth) {
    // Walk down through virtual links, collecting their joints; `to_parent` is the pose of the
    // current frame in the MJCF parent body, `chain` the joints with their poses in that frame.
    Eigen::Isometry3d to_parent = Eigen::Isometry3d::Identity();
    std::vector<PendingJoint> chain;
    urdf::JointConstSharedPtr joint = first_joint;
    while (true) {
      const Eigen::Isometry3d origin = ToIsometry(joint->parent_to_joint_origin_transform);
      to_parent = to_parent * origin;
      for (PendingJoint& pending : chain) pending.in_body = origin.inverse() * pending.in_body;
      const urdf::LinkConstSharedPtr child = model_.getLink(joint->child_link_name);
      if (!child) Fail("joint '" + joint->name + "' names a missing child link");
      if (joint->type != urdf::Joint::FIXED)
        chain.push_back({joint, Eigen::Isometry3d::Identity()});
      if (joint->type != urdf::Joint::FIXED && IsVirtual(*child)) {
        joint = child->child_joints[0];
        continue;
      }
      if (!child->inertial && !chain.empty() && !HasGeometry(*child) &&
          child->child_joints.empty()) {
        Fail("link '" + child->name + "' moves (joint '" + joint->name +
             "') but has no <inertial>");
      }
      EmitBody(*child, to_parent, chain, parent_body, out, depth);
      return;
    }
  }

  const urdf::ModelInterface& model_;
  std::string source_;
  const UrdfConversionOptions& options_;
  ConvertedRobot result_;
  std::set<std::string> names_;
};

}  // namespace

std::string FormatNumbers(std::initializer_list<double> values) {
  std::string text;
  char buffer[32];
  for (const double value : values) {
    // Snap values that are zero up to round-off: keeps the exported MJCF readable.
    const double cleaned = std::abs(value) < 1e-15 ? 0.0 : value;
    std::snprintf(buffer, sizeof(buffer), "%.10g", cleaned);
    if (!text.empty()) text += ' ';
    text += buffer;
  }
  return text;
}

ConvertedRobot ConvertUrdfString(const std::string& urdf_xml, const std::string& source_name,
                                 const UrdfConversionOptions& options) {
  std::string errors;
  const urdf::ModelInterfaceSharedPtr model = ParseCapturingErrors(urdf_xml, &errors);
  if (!model) {
    throw UrdfError(source_name + ": not a valid URDF" + (errors.empty() ? "" : ": " + errors));
  }
  return Converter(*model, source_name, options).Run();
}

ConvertedRobot ConvertUrdfFile(const std::string& urdf_path, const UrdfConversionOptions& options) {
  std::ifstream file(urdf_path);
  if (!file) throw UrdfError(urdf_path + ": cannot open the URDF file");
  std::stringstream text;
  text << file.rdbuf();
  return ConvertUrdfString(text.str(), urdf_path, options);
}

}  // namespace conchrc::twin
