// 3MF reader/writer on lib3mf 1.8's plain C interface (NMR_DLLInterfaces.h).
//
// Every lib3mf call returns an error code; failures are turned into IoError
// carrying lib3mf's own message (lib3mf_getlasterror). The package is read
// from and written to memory, so hairfab's file helpers report missing or
// unwritable files, and a failed lib3mf write leaves no partial file.
//
// Facts of lib3mf 1.8 this file relies on (checked against the library):
//  - MODELTRANSFORM::m_fFields[r][c] is the 3x4 matrix acting on column
//    vectors: x'_r = sum_c m[r][c] x_c + m[r][3]. (The XML attribute lists
//    the same numbers column by column: "m00 m01 m02 m10 ... m32".)
//  - A mesh with triangle colours must also carry a default property, or
//    the writer fails ("missing a default property").
//  - Triangles with a repeated vertex index are rejected by setgeometry.
//  - Colours with alpha 0 mean "no colour".
#include "hairfab/io/threemf.h"

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "Model/COM/NMR_DLLInterfaces.h"
#include "hairfab/core/image.h"
#include "hairfab/io/byte_reader.h"
#include "hairfab/util/atomic_file.h"
#include "hairfab/util/error.h"

namespace hairfab::io {
namespace {

constexpr int kMaxComponentDepth = 32;
// Components may instance an object many times, and nesting multiplies:
// a small file could expand to an unbounded mesh. Output vertices plus
// triangles are capped at max(kMinOutputBudget, kOutputPerFileByte * size).
constexpr std::size_t kMinOutputBudget = std::size_t(1) << 24;
constexpr std::size_t kOutputPerFileByte = 256;

// Owns one lib3mf instance.
class Handle {
 public:
  Handle() = default;
  explicit Handle(NMR::PLib3MFBase* p) : p_(p) {}
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  ~Handle() {
    if (p_) NMR::lib3mf_release(p_);
  }
  NMR::PLib3MFBase* get() const { return p_; }
  // Out-parameter for lib3mf's create functions (releases a previous instance).
  NMR::PLib3MFBase** out() {
    if (p_) NMR::lib3mf_release(p_);
    p_ = nullptr;
    return &p_;
  }

 private:
  NMR::PLib3MFBase* p_ = nullptr;
};

// Throws IoError with lib3mf's message when `result` is a failure.
class Checker {
 public:
  explicit Checker(std::string path) : path_(std::move(path)) {}
  void operator()(LIB3MFRESULT result, NMR::PLib3MFBase* instance, const char* what) const {
    if (result == LIB3MF_OK) return;
    std::string message;
    DWORD code = 0;
    LPCSTR text = nullptr;
    if (instance && NMR::lib3mf_getlasterror(instance, &code, &text) == LIB3MF_OK && text)
      message = text;
    if (message.empty()) message = "unknown lib3mf error";
    throw IoError(
        path_, std::string(what) + ": " + message + " (lib3mf error " + std::to_string(code) + ")");
  }
  [[noreturn]] void fail(const std::string& reason) const { throw IoError(path_, reason); }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

// 3x4 affine transform, double precision.
struct Affine {
  Eigen::Matrix3d linear = Eigen::Matrix3d::Identity();
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();

  static Affine from(const NMR::MODELTRANSFORM& t) {
    Affine a;
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) a.linear(r, c) = t.m_fFields[r][c];
      a.offset(r) = t.m_fFields[r][3];
    }
    return a;
  }
  Affine then(const Affine& outer) const {  // outer * this
    return {outer.linear * linear, outer.linear * offset + outer.offset};
  }
  bool is_identity() const { return linear.isIdentity(0) && offset.isZero(0); }
};

float srgb8_to_linear(std::uint8_t v) {
  return srgb_to_linear(static_cast<float>(v) / 255.f);
}

std::uint8_t linear_to_srgb8(float v) {
  if (!(v > 0.f)) return 0;  // also NaN
  float s = linear_to_srgb(std::min(v, 1.f));
  return static_cast<std::uint8_t>(std::clamp(s * 255.f + 0.5f, 0.f, 255.f));
}

// Accumulates the meshes of a model into one TriMesh.
class ModelReader {
 public:
  ModelReader(NMR::PLib3MFModel* model, const Checker& check, std::size_t budget)
      : model_(model), check_(check), budget_(budget) {}

  // Reserves the expanded size of `object` (vertices + triangles over all of
  // its component instances) against the budget, before anything is copied,
  // so an instancing bomb fails at once.
  void plan_object(NMR::PLib3MFModelObjectResource* object) {
    const std::size_t size = expanded_size(object, 0);
    if (size > budget_ - planned_)
      check_.fail("the build expands to more than " + std::to_string(budget_) +
                  " vertices + triangles (instancing out of proportion to the file size)");
    planned_ += size;
  }

  void add_object(NMR::PLib3MFModelObjectResource* object, const Affine& transform, int depth) {
    if (depth > kMaxComponentDepth)
      check_.fail("components nested deeper than " + std::to_string(kMaxComponentDepth) +
                  " levels (a cycle?)");
    BOOL is_mesh = false, is_components = false;
    check_(NMR::lib3mf_object_ismeshobject(object, &is_mesh), object, "object type");
    check_(NMR::lib3mf_object_iscomponentsobject(object, &is_components), object, "object type");
    if (is_mesh) {
      add_mesh(object, transform);
    } else if (is_components) {
      DWORD count = 0;
      check_(NMR::lib3mf_componentsobject_getcomponentcount(object, &count), object, "components");
      for (DWORD i = 0; i < count; ++i) {
        Handle component, child;
        check_(NMR::lib3mf_componentsobject_getcomponent(object, i, component.out()), object,
               "component");
        check_(NMR::lib3mf_component_getobjectresource(component.get(), child.out()),
               component.get(), "component object");
        Affine local;
        BOOL has_transform = false;
        check_(NMR::lib3mf_component_hastransform(component.get(), &has_transform), component.get(),
               "component transform");
        if (has_transform) {
          NMR::MODELTRANSFORM t;
          check_(NMR::lib3mf_component_gettransform(component.get(), &t), component.get(),
                 "component transform");
          local = Affine::from(t);
        }
        add_object(child.get(), local.then(transform), depth + 1);
      }
    }
  }

  // Fills mesh.colors (if any corner was coloured) and returns the mesh.
  TriMesh finish() {
    if (any_color_) {
      mesh_.colors.resize(mesh_.positions.size());
      for (std::size_t v = 0; v < mesh_.positions.size(); ++v)
        mesh_.colors[v] = color_count_[v] > 0
                              ? Vec3f((color_sum_[v] / color_count_[v]).cast<float>())
                              : fallback_color_[v];
    }
    return std::move(mesh_);
  }

 private:
  // Saturates at budget_ + 1.
  std::size_t expanded_size(NMR::PLib3MFModelObjectResource* object, int depth) {
    if (depth > kMaxComponentDepth)
      check_.fail("components nested deeper than " + std::to_string(kMaxComponentDepth) +
                  " levels (a cycle?)");
    DWORD id = 0;
    check_(NMR::lib3mf_resource_getresourceid(object, &id), object, "object id");
    if (auto it = expanded_size_.find(id); it != expanded_size_.end()) return it->second;
    BOOL is_mesh = false, is_components = false;
    check_(NMR::lib3mf_object_ismeshobject(object, &is_mesh), object, "object type");
    check_(NMR::lib3mf_object_iscomponentsobject(object, &is_components), object, "object type");
    std::size_t size = 0;
    if (is_mesh) {
      DWORD nv = 0, nt = 0;
      check_(NMR::lib3mf_meshobject_getvertexcount(object, &nv), object, "vertex count");
      check_(NMR::lib3mf_meshobject_gettrianglecount(object, &nt), object, "triangle count");
      size = std::size_t(nv) + nt;
    } else if (is_components) {
      DWORD count = 0;
      check_(NMR::lib3mf_componentsobject_getcomponentcount(object, &count), object, "components");
      for (DWORD i = 0; i < count && size <= budget_; ++i) {
        Handle component, child;
        check_(NMR::lib3mf_componentsobject_getcomponent(object, i, component.out()), object,
               "component");
        check_(NMR::lib3mf_component_getobjectresource(component.get(), child.out()),
               component.get(), "component object");
        size += expanded_size(child.get(), depth + 1);
      }
    }
    size = std::min(size, budget_ + 1);
    expanded_size_.emplace(id, size);
    return size;
  }

  void add_mesh(NMR::PLib3MFModelMeshObject* object, const Affine& transform) {
    DWORD nv = 0, nt = 0;
    check_(NMR::lib3mf_meshobject_getvertexcount(object, &nv), object, "vertex count");
    check_(NMR::lib3mf_meshobject_gettrianglecount(object, &nt), object, "triangle count");
    std::vector<NMR::MODELMESHVERTEX> vertices(nv);
    std::vector<NMR::MODELMESHTRIANGLE> triangles(nt);
    DWORD got = 0;
    if (nv) {
      check_(NMR::lib3mf_meshobject_getvertices(object, vertices.data(), nv, &got), object,
             "vertices");
      if (got != nv)
        check_.fail("lib3mf returned " + std::to_string(got) + " of " + std::to_string(nv) +
                    " vertices");
    }
    if (nt) {
      check_(NMR::lib3mf_meshobject_gettriangleindices(object, triangles.data(), nt, &got), object,
             "triangles");
      if (got != nt)
        check_.fail("lib3mf returned " + std::to_string(got) + " of " + std::to_string(nt) +
                    " triangles");
    }
    const std::size_t base = mesh_.positions.size();
    if (base + nv >= std::size_t(0xffffffffu)) check_.fail("too many vertices for 32-bit indices");
    const bool identity = transform.is_identity();
    for (DWORD i = 0; i < nv; ++i) {
      const float* p = vertices[i].m_fPosition;
      if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2]))
        check_.fail("vertex " + std::to_string(i) + " has a non-finite coordinate");
      Vec3f q(p[0], p[1], p[2]);
      if (!identity) {
        q = (transform.linear * q.cast<double>() + transform.offset).cast<float>();
        if (!q.allFinite())
          check_.fail("vertex " + std::to_string(i) + " is not finite after its transform");
      }
      mesh_.positions.push_back(q);
    }
    for (DWORD t = 0; t < nt; ++t) {
      Face f;
      for (int k = 0; k < 3; ++k) {
        DWORD idx = triangles[t].m_nIndices[k];
        if (idx >= nv)
          check_.fail("triangle " + std::to_string(t) + " refers to vertex " + std::to_string(idx) +
                      " of " + std::to_string(nv));
        f[k] = static_cast<std::uint32_t>(base + idx);
      }
      mesh_.faces.push_back(f);
    }
    read_colors(object, triangles, base, nv);
  }

  // Per-corner colours: colour groups directly, base materials through their
  // display colour. Everything is accumulated in linear RGB.
  void read_colors(NMR::PLib3MFModelMeshObject* object,
                   const std::vector<NMR::MODELMESHTRIANGLE>& triangles, std::size_t base,
                   DWORD nv) {
    color_sum_.resize(base + nv, Eigen::Vector3d::Zero());
    color_count_.resize(base + nv, 0);
    Vec3f fallback(1, 1, 1);
    {
      Handle defaults;
      if (NMR::lib3mf_object_createdefaultpropertyhandler(object, defaults.out()) == LIB3MF_OK &&
          defaults.get()) {
        // Ask for the kind first: getcolor does not say "no colour" for a
        // base material default.
        NMR::MODELMESHCOLOR_SRGB c{};
        NMR::eModelPropertyType type = NMR::MODELPROPERTYTYPE_NONE;
        DWORD group = 0, index = 0;
        if (NMR::lib3mf_defaultpropertyhandler_getpropertytype(defaults.get(), &type) ==
            LIB3MF_OK) {
          if (type == NMR::MODELPROPERTYTYPE_COLOR &&
              NMR::lib3mf_defaultpropertyhandler_getcolor(defaults.get(), 0, &c) != LIB3MF_OK)
            c = {};
          if (type == NMR::MODELPROPERTYTYPE_BASEMATERIALS &&
              NMR::lib3mf_defaultpropertyhandler_getbasematerial(defaults.get(), &group, &index) ==
                  LIB3MF_OK)
            c = material_color(group, index);
        }
        if (c.m_Alpha != 0)
          fallback = Vec3f(srgb8_to_linear(c.m_Red), srgb8_to_linear(c.m_Green),
                           srgb8_to_linear(c.m_Blue));
      }
    }
    fallback_color_.resize(base + nv, fallback);
    if (triangles.empty()) return;

    Handle handler;
    check_(NMR::lib3mf_meshobject_createpropertyhandler(object, handler.out()), object,
           "property handler");
    const std::size_t nt = triangles.size();
    std::vector<NMR::MODELMESH_TRIANGLECOLOR_SRGB> colors(nt);
    check_(NMR::lib3mf_propertyhandler_getcolorarray(handler.get(), colors.data()), handler.get(),
           "triangle colours");
    std::vector<DWORD> groups(nt, 0), indices(nt, 0);
    check_(NMR::lib3mf_propertyhandler_getbasematerialarray(handler.get(), groups.data(),
                                                            indices.data()),
           handler.get(), "triangle materials");
    auto add = [&](std::size_t v, std::uint8_t r, std::uint8_t g, std::uint8_t b) {
      color_sum_[v] += Eigen::Vector3d(srgb8_to_linear(r), srgb8_to_linear(g), srgb8_to_linear(b));
      ++color_count_[v];
      any_color_ = true;
    };
    for (std::size_t t = 0; t < nt; ++t) {
      if (groups[t] != 0) {
        NMR::MODELMESHCOLOR_SRGB c = material_color(groups[t], indices[t]);
        if (c.m_Alpha != 0)
          for (int k = 0; k < 3; ++k)
            add(base + triangles[t].m_nIndices[k], c.m_Red, c.m_Green, c.m_Blue);
        continue;
      }
      for (int k = 0; k < 3; ++k) {
        const NMR::MODELMESHCOLOR_SRGB& c = colors[t].m_Colors[k];
        if (c.m_Alpha != 0) add(base + triangles[t].m_nIndices[k], c.m_Red, c.m_Green, c.m_Blue);
      }
    }
  }

  NMR::MODELMESHCOLOR_SRGB material_color(DWORD group, DWORD index) {
    auto key = std::make_pair(group, index);
    auto it = material_cache_.find(key);
    if (it != material_cache_.end()) return it->second;
    NMR::MODELMESHCOLOR_SRGB c{};
    Handle material;
    if (NMR::lib3mf_model_getbasematerialbyid(model_, group, material.out()) == LIB3MF_OK &&
        material.get()) {
      DWORD count = 0;
      if (NMR::lib3mf_basematerial_getcount(material.get(), &count) == LIB3MF_OK && index < count)
        NMR::lib3mf_basematerial_getdisplaycolor(material.get(), index, &c.m_Red, &c.m_Green,
                                                 &c.m_Blue, &c.m_Alpha);
    }
    material_cache_.emplace(key, c);
    return c;
  }

  NMR::PLib3MFModel* model_;
  const Checker& check_;
  TriMesh mesh_;
  std::vector<Eigen::Vector3d> color_sum_;
  std::vector<std::uint32_t> color_count_;
  std::vector<Vec3f> fallback_color_;
  bool any_color_ = false;
  std::size_t budget_, planned_ = 0;
  std::map<DWORD, std::size_t> expanded_size_;  // resource id -> vertices + triangles
  std::map<std::pair<DWORD, DWORD>, NMR::MODELMESHCOLOR_SRGB> material_cache_;
};

// Applies the model unit: returns the LengthUnit and scales micrometre and
// foot files to millimetres.
LengthUnit apply_unit(DWORD unit, TriMesh& mesh) {
  float scale = 1.f;
  LengthUnit out = LengthUnit::kMillimeter;
  switch (unit) {
    case NMR::MODELUNIT_MICROMETER:
      scale = 1e-3f;
      break;
    case NMR::MODELUNIT_MILLIMETER:
      break;
    case NMR::MODELUNIT_CENTIMETER:
      out = LengthUnit::kCentimeter;
      break;
    case NMR::MODELUNIT_INCH:
      out = LengthUnit::kInch;
      break;
    case NMR::MODELUNIT_FOOT:
      scale = 304.8f;
      break;
    case NMR::MODELUNIT_METER:
      out = LengthUnit::kMeter;
      break;
    default:
      break;  // unknown enum value: keep lib3mf's default, millimetres
  }
  if (scale != 1.f)
    for (Vec3f& p : mesh.positions) p *= scale;
  return out;
}

TriMesh read_3mf_impl(const std::filesystem::path& path, const Checker& check) {
  std::vector<char> bytes = read_file_bytes(path);
  if (bytes.empty()) check.fail("empty file, expected a 3MF (ZIP) package");
  Handle model, reader;
  check(NMR::lib3mf_createmodel(model.out()), nullptr, "creating a model");
  check(NMR::lib3mf_model_queryreader(model.get(), MODELREADERCLASS_3MF, reader.out()), model.get(),
        "creating a reader");
  check(NMR::lib3mf_reader_readfrombuffer(reader.get(), reinterpret_cast<BYTE*>(bytes.data()),
                                          bytes.size()),
        reader.get(), "reading the 3MF package");

  ModelReader collect(model.get(), check,
                      std::max(kMinOutputBudget, kOutputPerFileByte * bytes.size()));
  Handle items;
  check(NMR::lib3mf_model_getbuilditems(model.get(), items.out()), model.get(), "build items");
  bool any_item = false;
  BOOL has_next = false;
  while (true) {
    check(NMR::lib3mf_builditemiterator_movenext(items.get(), &has_next), items.get(),
          "build items");
    if (!has_next) break;
    any_item = true;
    Handle item, object;
    check(NMR::lib3mf_builditemiterator_getcurrent(items.get(), item.out()), items.get(),
          "build item");
    check(NMR::lib3mf_builditem_getobjectresource(item.get(), object.out()), item.get(),
          "build item object");
    Affine transform;
    BOOL has_transform = false;
    check(NMR::lib3mf_builditem_hasobjecttransform(item.get(), &has_transform), item.get(),
          "build item transform");
    if (has_transform) {
      NMR::MODELTRANSFORM t;
      check(NMR::lib3mf_builditem_getobjecttransform(item.get(), &t), item.get(),
            "build item transform");
      transform = Affine::from(t);
    }
    collect.plan_object(object.get());
    collect.add_object(object.get(), transform, 0);
  }
  if (!any_item) {  // not printable as such, but the meshes are still there
    Handle meshes;
    check(NMR::lib3mf_model_getmeshobjects(model.get(), meshes.out()), model.get(), "mesh objects");
    while (true) {
      check(NMR::lib3mf_resourceiterator_movenext(meshes.get(), &has_next), meshes.get(),
            "mesh objects");
      if (!has_next) break;
      Handle object;
      check(NMR::lib3mf_resourceiterator_getcurrent(meshes.get(), object.out()), meshes.get(),
            "mesh object");
      collect.plan_object(object.get());
      collect.add_object(object.get(), Affine{}, 0);
    }
  }
  TriMesh mesh = collect.finish();
  DWORD unit = NMR::MODELUNIT_MILLIMETER;
  check(NMR::lib3mf_model_getunit(model.get(), &unit), model.get(), "unit");
  mesh.unit = apply_unit(unit, mesh);
  return mesh;
}

DWORD unit_to_3mf(LengthUnit unit) {
  switch (unit) {
    case LengthUnit::kCentimeter:
      return NMR::MODELUNIT_CENTIMETER;
    case LengthUnit::kMeter:
      return NMR::MODELUNIT_METER;
    case LengthUnit::kInch:
      return NMR::MODELUNIT_INCH;
    case LengthUnit::kMillimeter:
    case LengthUnit::kUnknown:
      break;
  }
  return NMR::MODELUNIT_MILLIMETER;
}

void write_3mf_impl(const TriMesh& mesh, const std::filesystem::path& path, const Checker& check) {
  Handle model;
  check(NMR::lib3mf_createmodel(model.out()), nullptr, "creating a model");
  check(NMR::lib3mf_model_setunit(model.get(), unit_to_3mf(mesh.unit)), model.get(), "unit");
  if (!mesh.faces.empty()) {
    const std::size_t nv = mesh.positions.size(), nt = mesh.faces.size();
    std::vector<NMR::MODELMESHVERTEX> vertices(nv);
    for (std::size_t i = 0; i < nv; ++i)
      for (int k = 0; k < 3; ++k) vertices[i].m_fPosition[k] = mesh.positions[i][k];
    std::vector<NMR::MODELMESHTRIANGLE> triangles(nt);
    for (std::size_t t = 0; t < nt; ++t)
      for (int k = 0; k < 3; ++k) triangles[t].m_nIndices[k] = mesh.faces[t][k];

    Handle object;
    check(NMR::lib3mf_model_addmeshobject(model.get(), object.out()), model.get(), "mesh object");
    check(NMR::lib3mf_meshobject_setgeometry(object.get(), vertices.data(), static_cast<DWORD>(nv),
                                             triangles.data(), static_cast<DWORD>(nt)),
          object.get(), "mesh geometry");
    if (!mesh.colors.empty()) {
      std::vector<NMR::MODELMESHCOLOR_SRGB> srgb(nv);
      Eigen::Vector3d mean = Eigen::Vector3d::Zero();
      for (std::size_t i = 0; i < nv; ++i) {
        const Vec3f& c = mesh.colors[i];
        srgb[i] = {linear_to_srgb8(c.x()), linear_to_srgb8(c.y()), linear_to_srgb8(c.z()), 255};
        mean += c.cast<double>();
      }
      std::vector<NMR::MODELMESH_TRIANGLECOLOR_SRGB> corners(nt);
      for (std::size_t t = 0; t < nt; ++t)
        for (int k = 0; k < 3; ++k) corners[t].m_Colors[k] = srgb[mesh.faces[t][k]];
      Handle handler;
      check(NMR::lib3mf_meshobject_createpropertyhandler(object.get(), handler.out()), object.get(),
            "property handler");
      check(NMR::lib3mf_propertyhandler_setgradientcolorarray(handler.get(), corners.data()),
            handler.get(), "triangle colours");
      // lib3mf requires an object-level default once triangles carry
      // properties; the mean colour is what a viewer without per-vertex
      // colours should show.
      mean /= static_cast<double>(nv);
      Handle defaults;
      check(NMR::lib3mf_object_createdefaultpropertyhandler(object.get(), defaults.out()),
            object.get(), "default property");
      check(NMR::lib3mf_defaultpropertyhandler_setcolorrgb(
                defaults.get(), linear_to_srgb8(float(mean.x())), linear_to_srgb8(float(mean.y())),
                linear_to_srgb8(float(mean.z()))),
            defaults.get(), "default colour");
    }
    Handle item;
    check(NMR::lib3mf_model_addbuilditem(model.get(), object.get(), nullptr, item.out()),
          model.get(), "build item");
  }
  Handle writer;
  check(NMR::lib3mf_model_querywriter(model.get(), MODELWRITERCLASS_3MF, writer.out()), model.get(),
        "creating a writer");
  ULONG64 size = 0;
  check(NMR::lib3mf_writer_getstreamsize(writer.get(), &size), writer.get(),
        "encoding the 3MF package");
  std::string bytes(static_cast<std::size_t>(size), '\0');
  check(NMR::lib3mf_writer_writetobuffer(writer.get(), reinterpret_cast<BYTE*>(bytes.data()), size),
        writer.get(), "encoding the 3MF package");
  write_bytes_atomically(path, bytes);
}

}  // namespace

TriMesh read_3mf(const std::filesystem::path& path) {
  Checker check(path.string());
  try {
    return read_3mf_impl(path, check);
  } catch (const Error&) {
    throw;
  } catch (const std::exception& e) {  // e.g. an NMR exception that slipped through
    check.fail(std::string("lib3mf failed: ") + e.what());
  } catch (...) {
    check.fail("lib3mf failed with an unknown exception");
  }
}

void write_3mf(const TriMesh& mesh, const std::filesystem::path& path) {
  mesh.validate();
  if (mesh.positions.size() >= 0xffffffffu || mesh.faces.size() >= 0xffffffffu)
    throw InvalidData("3mf: mesh too large for 32-bit indices");
  for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
    const Face& t = mesh.faces[f];
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2])
      throw InvalidData("3mf: face " + std::to_string(f) + " (" + std::to_string(t[0]) + " " +
                        std::to_string(t[1]) + " " + std::to_string(t[2]) +
                        ") repeats a vertex; 3MF forbids degenerate triangles");
  }
  Checker check(path.string());
  try {
    write_3mf_impl(mesh, path, check);
  } catch (const Error&) {
    throw;
  } catch (const std::exception& e) {
    check.fail(std::string("lib3mf failed: ") + e.what());
  } catch (...) {
    check.fail("lib3mf failed with an unknown exception");
  }
}

}  // namespace hairfab::io
