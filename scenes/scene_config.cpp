#include "scenes/scene_config.hpp"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <tiny_obj_loader.h>

#include "core/error.hpp"

namespace mcvo::scenes {
namespace {

namespace fs = std::filesystem;

std::string resolve(const std::string& base_dir, const std::string& p) {
  if (p.empty() || fs::path(p).is_absolute() || base_dir.empty()) return p;
  return (fs::path(base_dir) / p).string();
}

std::string where(const ConfigReader& r, const std::string& key) {
  return r.file() + ":" + std::to_string(r.line_of(key));
}

// CityOptions::check() starts its message with the field(s) at fault, e.g.
// "height_min_m/height_max_m: need ...": blame the first of them the file sets (else the first).
std::string field_at_fault(const ConfigReader& r, const std::string& why) {
  const std::string head = why.substr(0, why.find_first_of(": "));
  std::vector<std::string> fields;
  std::stringstream ss(head);
  for (std::string f; std::getline(ss, f, '/');)
    if (!f.empty()) fields.push_back(f);
  if (fields.empty()) return "generator";
  for (const std::string& f : fields)
    if (r.line_of(f) > 0) return f;
  return fields.front();
}

void read_city(ConfigReader& r, CityOptions& c) {
  int64_t seed = static_cast<int64_t>(c.seed);
  r.read("seed", seed, "city generator seed (same seed, same city)", 0);
  c.seed = static_cast<uint64_t>(seed);
  r.read("block_m", c.block_m, "street grid pitch: streets centred on x = k*block_m and y = k*block_m", 30, 1000);
  r.read("street_width_m", c.street_width_m, "street width curb to curb", 6, 100);
  r.read("sidewalk_m", c.sidewalk_m, "sidewalk width", 0, 20);
  r.read("curb_height_m", c.curb_height_m, "curb height", 0, 0.5);
  r.read("margin_blocks", c.margin_blocks, "blocks generated beyond the trajectory's bounding box on every side", 0, 20);
  r.read("height_min_m", c.height_min_m, "lowest building height", 1, 500);
  r.read("height_max_m", c.height_max_m, "highest building height", 1, 500);
  r.read("depth_min_m", c.depth_min_m, "shallowest building depth", 2, 200);
  r.read("depth_max_m", c.depth_max_m, "deepest building depth", 2, 200);
  r.read("frontage_min_m", c.frontage_min_m, "narrowest building frontage", 3, 200);
  r.read("frontage_max_m", c.frontage_max_m, "widest building frontage", 3, 200);
  r.read("setback_max_m", c.setback_max_m, "largest setback of a building behind the sidewalk", 0, 20);
  r.read("density", c.density, "share of lots with a building (others get a hedge or a fence)", 0, 1);
  r.read("lamp_spacing_m", c.lamp_spacing_m, "street lamp spacing along each side (sides staggered); 0 = none", 0, 1000);
  r.read("lamp_height_m", c.lamp_height_m, "street lamp mounting height", 2, 30);
  r.read("tree_spacing_m", c.tree_spacing_m, "tree spacing along each sidewalk; 0 = none", 0, 1000);
  r.read("parked_car_fraction", c.parked_car_fraction, "share of parking slots with a parked car", 0, 1);
  r.read("pole_spacing_m", c.pole_spacing_m, "sign pole spacing along each sidewalk; 0 = none", 0, 1000);
}

Material read_material(ConfigReader& r, const std::string& base_dir, bool require) {
  Material m;
  m.name = "";
  r.read("name", m.name, "material name (a standard name replaces that material)");
  std::string pattern = "uniform";
  r.read("pattern", pattern, "procedural pattern, or image (texture file)",
         [] {
           std::vector<std::string> v;
           std::stringstream ss(pattern_choices());
           for (std::string x; std::getline(ss, x, '|');) v.push_back(x);
           return v;
         }());
  parse_pattern(pattern, &m.pattern);
  double vis = m.albedo_vis, nir = m.albedo_nir, ev = 0, en = 0, contrast = m.contrast, scale = m.scale_m;
  r.read("albedo", vis, "visible-band grey reflectance", 0, 1);
  r.read("albedo_nir", nir, "NIR (850 nm) reflectance", 0, 1);
  r.read("emission", ev, "emitted radiance, visible band, W m^-2 sr^-1", 0, 1e6);
  r.read("emission_nir", en, "emitted radiance, NIR band, W m^-2 sr^-1", 0, 1e6);
  r.read("contrast", contrast, "relative amplitude of the pattern", 0, 1);
  r.read("scale_m", scale, "pattern scale, or the size of one image repeat (planar mapping)", 1e-3, 1e4);
  std::string tex;
  r.read("texture", tex, "image file for pattern: image (relative to the scenario file)");
  m.albedo_vis = static_cast<float>(vis);
  m.albedo_nir = static_cast<float>(nir);
  m.emission_vis = static_cast<float>(ev);
  m.emission_nir = static_cast<float>(en);
  m.contrast = static_cast<float>(contrast);
  m.scale_m = static_cast<float>(scale);
  if (require) {
    if (m.name.empty()) r.fail("name", "a material name");
    if (m.pattern == Pattern::kImage) {
      if (tex.empty()) r.fail("texture", "an image file for pattern: image");
      m.texture = resolve(base_dir, tex);
      if (!fs::exists(m.texture)) r.fail("texture", "an existing image file, not found: " + m.texture);
    } else if (!tex.empty()) {
      r.fail("texture", "pattern: image when a texture is given");
    }
  }
  r.finish();
  return m;
}

ObjectSpec read_object(ConfigReader& r, const std::string& base_dir, bool require) {
  ObjectSpec o;
  r.read("type", o.type, "object kind", {"box", "plane", "mesh"});
  r.read("material", o.material, "material name (standard or from scene.materials)");
  r.read("min", o.min, "box: lower corner [x, y, z] (world, m)", 3, 3);
  r.read("max", o.max, "box: upper corner [x, y, z] (world, m)", 3, 3);
  r.read("centre", o.centre, "plane: centre; mesh: translation [x, y, z] (world, m)", 3, 3);
  r.read("normal", o.normal, "plane: normal [x, y, z] (the lit side)", 3, 3);
  r.read("size", o.size, "plane: [width, height] in metres", 2, 2, 1e-6);
  r.read("file", o.file, "mesh: OBJ file (relative to the scenario file)");
  r.read("scale", o.scale, "mesh: uniform scale", 1e-6, 1e6);
  r.read("yaw_deg", o.yaw_deg, "mesh: rotation about the world z axis", -360, 360);
  o.where = where(r, "type");
  if (require) {
    if (o.type == "box") {
      for (int k = 0; k < 3; ++k)
        if (!(o.max[k] > o.min[k])) r.fail("max", "max > min on every axis");
    } else if (o.type == "plane") {
      if (Vec3(o.normal[0], o.normal[1], o.normal[2]).norm() < 1e-9) r.fail("normal", "a non-zero normal");
    } else if (o.type == "mesh") {
      if (o.file.empty()) r.fail("file", "an OBJ file for type: mesh");
      o.file = resolve(base_dir, o.file);
      if (!fs::exists(o.file)) r.fail("file", "an existing OBJ file, not found: " + o.file);
    }
  }
  r.finish();
  return o;
}

Lamp read_lamp(ConfigReader& r) {
  Lamp l;
  std::vector<double> pos = {0, 0, 5}, dir = {0, 0, -1};
  double cone = 180, edge = 10;
  r.read("position", pos, "lamp position [x, y, z] (world, m)", 3, 3);
  r.read("direction", dir, "spot axis [x, y, z]", 3, 3);
  r.read("intensity_w_sr", l.intensity_vis_w_sr, "radiant intensity on the axis, visible band, W/sr", 0, 1e7);
  r.read("intensity_nir_w_sr", l.intensity_nir_w_sr, "radiant intensity on the axis, NIR band, W/sr", 0, 1e7);
  r.read("cone_deg", cone, "half angle of full intensity (180 = point lamp)", 0, 180);
  r.read("edge_deg", edge, "width of the smooth edge outside the cone", 0, 90);
  r.read("reach_m", l.reach_m, "range beyond which the lamp is ignored (0 = from intensity and lights.cutoff)", 0, 1e5);
  r.finish();
  l.position = Vec3(pos[0], pos[1], pos[2]);
  Vec3 d(dir[0], dir[1], dir[2]);
  if (d.norm() < 1e-9) r.fail("direction", "a non-zero direction");
  l.direction = d.normalized();
  if (cone >= 180) {
    l.cos_inner = l.cos_outer = -1;
  } else {
    l.cos_inner = std::cos(cone * M_PI / 180);
    l.cos_outer = std::cos(std::min(180.0, cone + edge) * M_PI / 180);
  }
  return l;
}

Eigen::Matrix3d rot_z(double yaw) {
  return Eigen::AngleAxisd(yaw, Vec3::UnitZ()).toRotationMatrix();
}

}  // namespace

SceneOptions read_scene_options(const YAML::Node& node, const std::string& file, const std::string& base_dir,
                                std::vector<KeyDoc>* docs) {
  SceneOptions o;
  ConfigReader r(node, file, "scene", docs);
  r.read("generator", o.generator, "procedural generator", {"city", "none"});
  read_city(r, o.city);
  const std::string why = o.city.check();
  if (!why.empty()) r.fail(field_at_fault(r, why), why);

  // List entries: documented once under key[] with their defaults, then read item by item.
  {
    ConfigReader d(YAML::Node(), file, "scene.materials[]", docs);
    read_material(d, base_dir, false);
    ConfigReader od(YAML::Node(), file, "scene.objects[]", docs);
    read_object(od, base_dir, false);
    ConfigReader ld(YAML::Node(), file, "scene.lamps[]", docs);
    read_lamp(ld);
    if (docs) {
      docs->push_back(KeyDoc{"scene.materials", "list of maps", "[]", "", "materials (keys scene.materials[].*)"});
      docs->push_back(KeyDoc{"scene.objects", "list of maps", "[]", "", "explicit objects (keys scene.objects[].*)"});
      docs->push_back(KeyDoc{"scene.lamps", "list of maps", "[]", "", "explicit lamps (keys scene.lamps[].*)"});
    }
  }
  auto list = [&](const std::string& key) {
    YAML::Node n = r.raw(key);
    if (n.IsDefined() && !n.IsNull() && !n.IsSequence()) r.fail(key, "a list of maps");
    return n;
  };
  YAML::Node mats = list("materials"), objs = list("objects"), lamps = list("lamps");
  if (mats.IsSequence())
    for (size_t i = 0; i < mats.size(); ++i) {
      ConfigReader mr(mats[i], file, "scene.materials[" + std::to_string(i) + "]");
      o.materials.push_back(read_material(mr, base_dir, true));
      o.material_where.push_back(where(mr, "name"));
    }
  if (objs.IsSequence())
    for (size_t i = 0; i < objs.size(); ++i) {
      ConfigReader orr(objs[i], file, "scene.objects[" + std::to_string(i) + "]");
      o.objects.push_back(read_object(orr, base_dir, true));
    }
  if (lamps.IsSequence())
    for (size_t i = 0; i < lamps.size(); ++i) {
      ConfigReader lr(lamps[i], file, "scene.lamps[" + std::to_string(i) + "]");
      o.lamps.push_back(read_lamp(lr));
    }
  r.finish();
  // Object materials must exist (standard library or scene.materials).
  SceneDesc probe;
  add_standard_materials(&probe);
  for (const Material& m : o.materials)
    if (probe.find_material(m.name) < 0) probe.add_material(m);
  for (size_t i = 0; i < o.objects.size(); ++i)
    if (probe.find_material(o.objects[i].material) < 0)
      throw InputError(file, 0, "scene.objects[" + std::to_string(i) + "].material",
                       "a known material, got '" + o.objects[i].material + "'");
  return o;
}

namespace {

// Line (1-based) of the first face in the OBJ text whose vertex or texcoord index is out of
// range, 0 if none: tinyobjloader only warns about the file's last line, the user needs the face.
int first_bad_face_line(const std::string& path, std::string* corner) {
  std::ifstream in(path);
  std::string line;
  int ln = 0;
  long nv = 0, nt = 0;
  while (std::getline(in, line)) {
    ++ln;
    std::istringstream ss(line);
    std::string tag;
    if (!(ss >> tag)) continue;
    if (tag == "v") ++nv;
    else if (tag == "vt") ++nt;
    else if (tag == "f")
      for (std::string c; ss >> c;) {
        const size_t s1 = c.find('/');
        long vi = std::strtol(c.c_str(), nullptr, 10), ti = 0;
        if (s1 != std::string::npos && s1 + 1 < c.size() && c[s1 + 1] != '/')
          ti = std::strtol(c.c_str() + s1 + 1, nullptr, 10);
        if (vi < 0) vi += nv + 1;
        if (ti < 0) ti += nt + 1;
        if (vi < 1 || vi > nv || (s1 != std::string::npos && ti != 0 && (ti < 1 || ti > nt))) {
          *corner = c;
          return ln;
        }
      }
  }
  return 0;
}

}  // namespace

ObjMesh load_obj(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path, 0, "", "cannot open the OBJ file");
  // Indices first: tinyobjloader's triangulation would read out-of-range vertices.
  std::string corner;
  if (const int bad = first_bad_face_line(path, &corner); bad > 0)
    throw InputError(path, bad, "", "face index " + corner + " refers to a missing vertex or texcoord");
  // Parsing by tinyobjloader (Debian's libtinyobjloader-dev); polygons are triangulated by it,
  // material libraries are ignored (no MaterialReader).
  tinyobj::attrib_t attrib;
  std::vector<tinyobj::shape_t> shapes;
  std::vector<tinyobj::material_t> materials;
  std::string warn, err;
  const bool ok = tinyobj::LoadObj(&attrib, &shapes, &materials, &warn, &err, &in, nullptr, true);
  if (!ok) throw InputError(path, 0, "", "a readable OBJ file: " + err);
  for (const float x : attrib.vertices)
    if (!std::isfinite(x)) throw InputError(path, 0, "", "finite vertex coordinates");
  const size_t nv = attrib.vertices.size() / 3, nt = attrib.texcoords.size() / 2;
  ObjMesh mesh;
  bool any_uv = false;
  // One output vertex per triangle corner (a corner is a (position, texcoord) pair).
  for (const tinyobj::shape_t& sh : shapes) {
    const std::vector<tinyobj::index_t>& idx = sh.mesh.indices;
    for (size_t k = 0; k + 2 < idx.size(); k += 3) {
      const uint32_t base = static_cast<uint32_t>(mesh.vertices.size());
      for (int c = 0; c < 3; ++c) {
        const tinyobj::index_t& ix = idx[k + c];
        if (ix.vertex_index < 0 || static_cast<size_t>(ix.vertex_index) >= nv)
          throw InputError(path, 0, "", "face indices that refer to existing vertices");
        const size_t v = static_cast<size_t>(ix.vertex_index);
        mesh.vertices.emplace_back(attrib.vertices[3 * v], attrib.vertices[3 * v + 1], attrib.vertices[3 * v + 2]);
        if (ix.texcoord_index >= 0 && static_cast<size_t>(ix.texcoord_index) < nt) {
          const size_t t = static_cast<size_t>(ix.texcoord_index);
          mesh.uvs.emplace_back(attrib.texcoords[2 * t], attrib.texcoords[2 * t + 1]);
          any_uv = true;
        } else {
          mesh.uvs.push_back(Vec2f::Zero());
        }
      }
      mesh.triangles.push_back({base, base + 1, base + 2});
    }
  }
  if (mesh.triangles.empty()) throw InputError(path, 0, "", "a mesh with at least one face (degenerate mesh)");
  double area = 0;
  for (const auto& t : mesh.triangles) {
    const Vec3f a = mesh.vertices[t[0]], b = mesh.vertices[t[1]], c = mesh.vertices[t[2]];
    area += 0.5 * static_cast<double>((b - a).cross(c - a).norm());
  }
  if (!(area > 1e-12)) throw InputError(path, 0, "", "a mesh with non-zero area (degenerate mesh)");
  if (!any_uv) mesh.uvs.clear();
  return mesh;
}

SceneDesc build_scene(const SceneOptions& o, const Bounds& region) {
  SceneDesc s;
  add_standard_materials(&s);
  for (const Material& m : o.materials) {
    const int k = s.find_material(m.name);
    if (k >= 0) s.materials[k] = m;
    else s.add_material(m);
  }
  if (o.generator == "city") {
    Bounds r = region;
    if (r.empty()) r.extend(Vec3::Zero());
    generate_city(o.city, r, &s);
  }
  for (size_t i = 0; i < o.objects.size(); ++i) {
    const ObjectSpec& spec = o.objects[i];
    Object obj;
    obj.material = s.find_material(spec.material);
    obj.seed = static_cast<uint32_t>(1000 + i);
    if (spec.type == "box") {
      const Vec3 lo(spec.min[0], spec.min[1], spec.min[2]), hi(spec.max[0], spec.max[1], spec.max[2]);
      obj.origin = lo.cast<float>();
      s.add_box(lo, hi, s.add_object(obj));
    } else if (spec.type == "plane") {
      const Vec3 c(spec.centre[0], spec.centre[1], spec.centre[2]);
      const Vec3 n = Vec3(spec.normal[0], spec.normal[1], spec.normal[2]).normalized();
      // In-plane axes: horizontal "right" where possible, so vertical planes stand upright.
      Vec3 up = std::fabs(n.z()) < 0.9 ? Vec3::UnitZ() : Vec3::UnitY();
      const Vec3 right = up.cross(n).normalized();
      up = n.cross(right);
      const Vec3 a = 0.5 * spec.size[0] * right, b = 0.5 * spec.size[1] * up;
      obj.origin = (c - a - b).cast<float>();
      const int id = s.add_object(obj);
      s.add_quad(c - a - b, c + a - b, c + a + b, c - a + b, id);
    } else {
      ObjMesh mesh = load_obj(spec.file);
      const Eigen::Matrix3d R = rot_z(spec.yaw_deg * M_PI / 180);
      const Vec3 t(spec.centre[0], spec.centre[1], spec.centre[2]);
      for (Vec3f& v : mesh.vertices) v = (R * (spec.scale * v.cast<double>()) + t).cast<float>();
      obj.has_uv = !mesh.uvs.empty();
      obj.origin = t.cast<float>();
      s.add_mesh(mesh.vertices, mesh.triangles, mesh.uvs, s.add_object(obj));
    }
  }
  for (const Lamp& l : o.lamps) s.lamps.push_back(l);
  const std::string why = s.check();
  if (!why.empty()) throw InputError("scene", 0, "scene", "a consistent scene: " + why);
  return s;
}

}  // namespace mcvo::scenes
