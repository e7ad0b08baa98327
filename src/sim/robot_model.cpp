#include "twinsight/sim/robot_model.hpp"

#include <boost/property_tree/ptree.hpp>
#include <boost/property_tree/xml_parser.hpp>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "twinsight/core/paths.hpp"

namespace twinsight::sim {
namespace {

namespace pt = boost::property_tree;

std::vector<double> numbers(const std::string& text, std::size_t n, const std::string& what) {
  std::istringstream s(text);
  std::vector<double> v;
  double x = 0;
  while (s >> x) v.push_back(x);
  if (v.size() != n)
    throw std::runtime_error("expected " + std::to_string(n) + " numbers in " + what + ", got '" +
                             text + "'");
  return v;
}

Eigen::Isometry3d parse_origin(const pt::ptree& parent, const std::string& where) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  const auto o = parent.get_child_optional("origin");
  if (!o) return t;
  const auto xyz = numbers(o->get<std::string>("<xmlattr>.xyz", "0 0 0"), 3, where + " origin xyz");
  const auto rpy = numbers(o->get<std::string>("<xmlattr>.rpy", "0 0 0"), 3, where + " origin rpy");
  t.translation() = Eigen::Vector3d(xyz[0], xyz[1], xyz[2]);
  t.linear() = (Eigen::AngleAxisd(rpy[2], Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(rpy[1], Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(rpy[0], Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  return t;
}

Eigen::Vector4f parse_rgba(const std::string& text, const std::string& where) {
  const auto v = numbers(text, 4, where);
  return {static_cast<float>(v[0]), static_cast<float>(v[1]), static_cast<float>(v[2]),
          static_cast<float>(v[3])};
}

UrdfVisual parse_visual(const pt::ptree& v, const Urdf& urdf, const std::string& where) {
  UrdfVisual out;
  out.origin = parse_origin(v, where);
  out.mesh_file = v.get<std::string>("geometry.mesh.<xmlattr>.filename", "");
  if (const auto m = v.get_child_optional("material")) {
    out.material = m->get<std::string>("<xmlattr>.name", "");
    if (const auto c = m->get_optional<std::string>("color.<xmlattr>.rgba")) {
      out.rgba = parse_rgba(*c, where + " material colour");
    } else if (const auto it = urdf.materials.find(out.material); it != urdf.materials.end()) {
      out.rgba = it->second;
    }
  }
  return out;
}

UrdfLink parse_link(const pt::ptree& node, const Urdf& urdf, const UrdfOptions& options) {
  UrdfLink link;
  link.name = node.get<std::string>("<xmlattr>.name");
  for (const auto& [ltag, lnode] : node) {
    if (ltag == "visual") {
      link.visuals.push_back(parse_visual(lnode, urdf, "link " + link.name));
    } else if (ltag == "<xmlcomment>" && options.restore_commented_visuals) {
      // A commented-out block "<!--visual> ... </collision-->": restore the
      // tags the comment markers swallowed and parse it as XML.
      const std::string text = lnode.data();
      if (text.rfind("visual>", 0) != 0) continue;
      std::istringstream s("<root><" + text + "></root>");
      pt::ptree frag;
      pt::read_xml(s, frag);
      for (const auto& [ftag, fnode] : frag.get_child("root")) {
        if (ftag != "visual") continue;
        UrdfVisual v = parse_visual(fnode, urdf, "link " + link.name + " (comment)");
        v.from_comment = true;
        link.visuals.push_back(v);
      }
    }
  }
  return link;
}

UrdfJoint parse_joint(const pt::ptree& node) {
  UrdfJoint j;
  j.name = node.get<std::string>("<xmlattr>.name");
  const std::string type = node.get<std::string>("<xmlattr>.type");
  if (type == "fixed")
    j.type = JointType::kFixed;
  else if (type == "continuous")
    j.type = JointType::kContinuous;
  else if (type == "revolute")
    j.type = JointType::kRevolute;
  else if (type == "prismatic")
    j.type = JointType::kPrismatic;
  else
    throw std::runtime_error("joint " + j.name + ": unknown type '" + type + "'");
  j.parent = node.get<std::string>("parent.<xmlattr>.link");
  j.child = node.get<std::string>("child.<xmlattr>.link");
  j.origin = parse_origin(node, "joint " + j.name);
  const auto ax =
      numbers(node.get<std::string>("axis.<xmlattr>.xyz", "1 0 0"), 3, "joint " + j.name + " axis");
  j.axis = Eigen::Vector3d(ax[0], ax[1], ax[2]);
  if (j.axis.norm() > 0) j.axis.normalize();
  return j;
}

/// The materials, then the links and joints in file order, of the `robot` element.
void parse_robot_element(const pt::ptree& robot, const UrdfOptions& options, Urdf& urdf) {
  urdf.name = robot.get<std::string>("<xmlattr>.name", "");
  for (const auto& [tag, node] : robot) {
    if (tag == "material") {
      if (const auto c = node.get_optional<std::string>("color.<xmlattr>.rgba")) {
        urdf.materials[node.get<std::string>("<xmlattr>.name")] = parse_rgba(*c, "material");
      }
    }
  }
  for (const auto& [tag, node] : robot) {
    if (tag == "link") {
      urdf.links.push_back(parse_link(node, urdf, options));
    } else if (tag == "joint") {
      urdf.joints.push_back(parse_joint(node));
    }
  }
}

}  // namespace

Urdf parse_urdf(const std::string& path, const UrdfOptions& options) {
  pt::ptree tree;
  try {
    pt::read_xml(path, tree);
  } catch (const std::exception& e) {
    throw std::runtime_error(path + ": cannot parse URDF: " + e.what());
  }
  Urdf urdf;
  try {
    parse_robot_element(tree.get_child("robot"), options, urdf);
  } catch (const pt::ptree_error& e) {
    throw std::runtime_error(path + ": malformed URDF: " + e.what());
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(path + ": " + e.what());
  }
  for (const auto& l : urdf.links) {
    bool is_child = false;
    for (const auto& j : urdf.joints) is_child = is_child || j.child == l.name;
    if (!is_child) {
      urdf.root_link = l.name;
      break;
    }
  }
  if (urdf.root_link.empty()) throw std::runtime_error(path + ": URDF has no root link");
  return urdf;
}

RobotModel RobotModel::load(const std::string& urdf_path, float cluster_cell_m,
                            const UrdfOptions& options) {
  RobotModel m;
  m.urdf_ = parse_urdf(urdf_path, options);
  for (const auto& l : m.urdf_.links) m.link_names_.push_back(l.name);
  for (const auto& j : m.urdf_.joints) {
    if (j.type != JointType::kFixed) m.joint_names_.push_back(j.name);
  }
  m.root_ = m.link_index(m.urdf_.root_link);
  // Topological order from the root.
  std::vector<int> frontier{m.root_};
  while (!frontier.empty()) {
    const int link = frontier.back();
    frontier.pop_back();
    for (std::size_t ji = 0; ji < m.urdf_.joints.size(); ++ji) {
      const auto& j = m.urdf_.joints[ji];
      if (j.parent != m.link_names_[static_cast<std::size_t>(link)]) continue;
      const int child = m.link_index(j.child);
      if (child < 0)
        throw std::runtime_error(urdf_path + ": joint " + j.name + " has unknown child " + j.child);
      m.fk_order_.push_back({static_cast<int>(ji), link, child,
                             j.type == JointType::kFixed ? -1 : m.joint_index(j.name)});
      frontier.push_back(child);
    }
  }
  const std::filesystem::path dir = std::filesystem::path(urdf_path).parent_path();
  for (std::size_t li = 0; li < m.urdf_.links.size(); ++li) {
    for (const auto& v : m.urdf_.links[li].visuals) {
      if (v.mesh_file.empty()) continue;
      std::string file = v.mesh_file;
      if (file.rfind("package://", 0) == 0) file = file.substr(file.find('/', 10) + 1);
      const TriMesh raw = load_binary_stl((dir / file).string());
      RobotPart part;
      part.link = static_cast<int>(li);
      part.mesh = simplify_by_clustering(raw, cluster_cell_m);
      for (auto& p : part.mesh.vertices) p = (v.origin.cast<float>() * p).eval();
      part.rgb = v.rgba.head<3>();
      part.material = v.material;
      m.parts_.push_back(std::move(part));
    }
  }
  return m;
}

int RobotModel::joint_index(const std::string& name) const {
  for (std::size_t i = 0; i < joint_names_.size(); ++i) {
    if (joint_names_[i] == name) return static_cast<int>(i);
  }
  return -1;
}

int RobotModel::link_index(const std::string& name) const {
  for (std::size_t i = 0; i < link_names_.size(); ++i) {
    if (link_names_[i] == name) return static_cast<int>(i);
  }
  return -1;
}

std::size_t RobotModel::triangle_count() const {
  std::size_t n = 0;
  for (const auto& p : parts_) n += p.mesh.triangles.size();
  return n;
}

std::vector<Eigen::Isometry3d> RobotModel::forward_kinematics(const std::vector<double>& q) const {
  std::vector<Eigen::Isometry3d> t(link_names_.size(), Eigen::Isometry3d::Identity());
  for (const auto& s : fk_order_) {
    const auto& j = urdf_.joints[static_cast<std::size_t>(s.joint)];
    Eigen::Isometry3d motion = Eigen::Isometry3d::Identity();
    const double a = (s.q_index >= 0 && static_cast<std::size_t>(s.q_index) < q.size())
                         ? q[static_cast<std::size_t>(s.q_index)]
                         : 0.0;
    if (j.type == JointType::kPrismatic) {
      motion.translation() = j.axis * a;
    } else if (j.type != JointType::kFixed) {
      motion.linear() = Eigen::AngleAxisd(a, j.axis).toRotationMatrix();
    }
    t[static_cast<std::size_t>(s.child)] =
        t[static_cast<std::size_t>(s.parent)] * j.origin * motion;
  }
  return t;
}

std::string default_urdf_path() {
  return data_layout().data_dir + "/robot_model/igus_op/igus_op.urdf";
}

}  // namespace twinsight::sim
