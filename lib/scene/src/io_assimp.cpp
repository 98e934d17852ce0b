/// Geometry loading through assimp: the node tree is walked by hand so that every mesh keeps its
/// name (aiProcess_PreTransformVertices would merge meshes by material and lose the names).
#include <beyond/core/error.hpp>
#include <beyond/core/json_util.hpp>
#include <beyond/scene/io.hpp>
#include <beyond/scene/name_patterns.hpp>

#include "io_internal.hpp"

#include <assimp/material.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <assimp/IOStream.hpp>
#include <assimp/IOSystem.hpp>
#include <assimp/Importer.hpp>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <cmath>
#include <functional>
#include <memory>
#include <unordered_map>

namespace beyond {

namespace {

/// What a material looks like without a renderer that samples textures: its diffuse colour and,
/// when it has one that could be read, its diffuse texture (8-bit BGR).
struct MaterialLook {
  Vec3f diffuse = Vec3f::Ones();
  cv::Mat texture;
};

Vec3f srgb_to_linear_rgb(double r, double g, double b) {
  return Vec3f(static_cast<float>(io_detail::srgb_to_linear_unit(r)),
               static_cast<float>(io_detail::srgb_to_linear_unit(g)),
               static_cast<float>(io_detail::srgb_to_linear_unit(b)));
}

/// The texel at uv (assimp's convention: origin bottom-left), nearest, the texture repeated.
cv::Vec3b texel_bgr(const cv::Mat& bgr, double u, double v) {
  u -= std::floor(u);
  v -= std::floor(v);
  const int x = std::min(bgr.cols - 1, static_cast<int>(u * bgr.cols));
  const int y = std::min(bgr.rows - 1, static_cast<int>((1.0 - v) * bgr.rows));
  return bgr.at<cv::Vec3b>(y, x);
}

struct Walker {
  const aiScene* ai = nullptr;
  Scene* scene = nullptr;
  bool want_normals = false, want_colors = false, want_uvs = false;
  /// When set (one per material): vertex colours come from the materials, not the meshes.
  const std::vector<MaterialLook>* looks = nullptr;
  std::vector<std::string> names;
  std::unordered_map<std::string, int32_t> name_index;
  std::vector<int32_t> tri_name;
  // The element each triangle belongs to: the nearest node, the mesh's own or an ancestor, whose
  // name is not anonymous (one element per node, even when two nodes share a name), and each
  // element's nearest such ancestor (-1: none), added as elements of their own as needed.
  std::vector<std::string> elements;
  std::vector<int32_t> element_parent;
  std::unordered_map<const aiNode*, int32_t> element_index;
  std::unordered_map<const aiNode*, const aiNode*> named_parent;  // owner -> its named ancestor
  std::vector<int32_t> tri_element;
  std::vector<int32_t> tri_material;  ///< each triangle's aiScene material index
  std::vector<char> tri_has_uv;       ///< whether each triangle's mesh has texture coordinates

  int32_t element_of(const aiNode* owner) {
    const auto it = element_index.find(owner);
    if (it != element_index.end()) return it->second;
    const auto up = named_parent.find(owner);
    const int32_t parent = up != named_parent.end() && up->second ? element_of(up->second) : -1;
    const auto index = static_cast<int32_t>(elements.size());
    element_index.emplace(owner, index);
    elements.emplace_back(owner ? owner->mName.C_Str() : "");
    element_parent.push_back(parent);
    return index;
  }

  int32_t intern(const std::string& name) {
    const auto [it, fresh] = name_index.emplace(name, static_cast<int32_t>(names.size()));
    if (fresh) names.push_back(name);
    return it->second;
  }

  void add_mesh(const aiMesh& m, const aiMatrix4x4& world, const std::string& node_name,
                const aiNode* owner) {
    const auto base = static_cast<int>(scene->positions.size());
    aiMatrix3x3 normal_m(world);
    normal_m.Inverse().Transpose();
    const bool identity = world.IsIdentity();
    for (unsigned i = 0; i < m.mNumVertices; ++i) {
      const aiVector3D p = world * m.mVertices[i];
      scene->positions.emplace_back(p.x, p.y, p.z);
      if (want_normals) {
        if (m.HasNormals()) {
          aiVector3D n = m.mNormals[i];
          if (!identity) {  // left untouched otherwise, so a load/save round trip is exact
            n = normal_m * n;
            const ai_real len = n.Length();
            if (len > 0) n /= len;
          }
          scene->normals.emplace_back(n.x, n.y, n.z);
        } else {
          scene->normals.push_back(Vec3f::Zero());  // filled from the faces below
        }
      }
      if (want_colors) {
        if (looks) {
          const MaterialLook& look = (*looks)[m.mMaterialIndex];
          const bool uv_ok = m.HasTextureCoords(0) && std::isfinite(m.mTextureCoords[0][i].x) &&
                             std::isfinite(m.mTextureCoords[0][i].y);
          if (!look.texture.empty() && uv_ok) {
            const cv::Vec3b t =
                texel_bgr(look.texture, m.mTextureCoords[0][i].x, m.mTextureCoords[0][i].y);
            scene->colors.push_back(srgb_to_linear_rgb(t[2] / 255.0, t[1] / 255.0, t[0] / 255.0));
          } else {
            scene->colors.push_back(look.diffuse);
          }
        } else if (m.HasVertexColors(0)) {
          const aiColor4D& c = m.mColors[0][i];
          scene->colors.emplace_back(c.r, c.g, c.b);
        } else {
          scene->colors.push_back(Vec3f::Ones());
        }
      }
      if (want_uvs) {
        if (m.HasTextureCoords(0))
          scene->uvs.emplace_back(m.mTextureCoords[0][i].x, m.mTextureCoords[0][i].y);
        else
          scene->uvs.push_back(Vec2f::Zero());
      }
    }
    const std::string mesh_name = m.mName.length > 0 ? std::string(m.mName.C_Str()) : node_name;
    const int32_t ni = intern(mesh_name);
    const int32_t ei = element_of(owner);
    for (unsigned f = 0; f < m.mNumFaces; ++f) {
      const aiFace& face = m.mFaces[f];
      if (face.mNumIndices != 3) continue;  // points and lines are not surfaces
      const Vec3i tri(base + static_cast<int>(face.mIndices[0]),
                      base + static_cast<int>(face.mIndices[1]),
                      base + static_cast<int>(face.mIndices[2]));
      scene->triangles.push_back(tri);
      tri_material.push_back(static_cast<int32_t>(m.mMaterialIndex));
      tri_has_uv.push_back(m.HasTextureCoords(0) ? 1 : 0);
      tri_name.push_back(ni);
      tri_element.push_back(ei);
      if (want_normals && !m.HasNormals()) {
        // Area-weighted vertex normals for a mesh that has none while others do.
        const Vec3f& a = scene->positions[static_cast<size_t>(tri[0])];
        const Vec3f n = (scene->positions[static_cast<size_t>(tri[1])] - a)
                            .cross(scene->positions[static_cast<size_t>(tri[2])] - a);
        for (int k = 0; k < 3; ++k) scene->normals[static_cast<size_t>(tri[k])] += n;
      }
    }
    if (want_normals && !m.HasNormals())
      for (size_t v = static_cast<size_t>(base); v < scene->normals.size(); ++v)
        if (scene->normals[v].norm() > 0) scene->normals[v].normalize();
  }

  void walk(const aiNode& node, const aiMatrix4x4& parent, const aiNode* named_ancestor) {
    const aiMatrix4x4 world = parent * node.mTransformation;
    const std::string node_name = node.mName.C_Str();
    const aiNode* owner =
        is_anonymous_node_name(node_name) && named_ancestor ? named_ancestor : &node;
    if (owner == &node) named_parent.emplace(&node, named_ancestor);
    for (unsigned i = 0; i < node.mNumMeshes; ++i)
      add_mesh(*ai->mMeshes[node.mMeshes[i]], world, node_name, owner);
    for (unsigned c = 0; c < node.mNumChildren; ++c) walk(*node.mChildren[c], world, owner);
  }
};

constexpr int kImageFlags = cv::IMREAD_COLOR | cv::IMREAD_IGNORE_ORIENTATION;

/// The name of a material's base-colour (else diffuse) texture; false when it has none.
bool material_texture_name(const aiMaterial& mat, aiString& name) {
  return mat.GetTexture(aiTextureType_BASE_COLOR, 0, &name) == AI_SUCCESS ||
         mat.GetTexture(aiTextureType_DIFFUSE, 0, &name) == AI_SUCCESS;
}

/// An embedded texture (a glb's image) as 8-bit BGR; empty when it cannot be decoded.
cv::Mat decode_embedded(const aiTexture& t) {
  if (t.mHeight == 0) {  // compressed (PNG, JPEG): mWidth is its size in bytes
    const cv::Mat bytes(1, static_cast<int>(t.mWidth), CV_8UC1, t.pcData);
    return cv::imdecode(bytes, kImageFlags);
  }
  // Raw BGRA texels.
  const cv::Mat bgra(static_cast<int>(t.mHeight), static_cast<int>(t.mWidth), CV_8UC4, t.pcData);
  cv::Mat image(bgra.rows, bgra.cols, CV_8UC3);
  const int from_to[] = {0, 0, 1, 1, 2, 2};
  cv::mixChannels(&bgra, 1, &image, 1, from_to, 3);
  return image;
}

/// Each material's base-colour (else diffuse) texture as 8-bit BGR, empty for a material
/// without one: embedded (a glb's images) or a file beside the mesh.
std::vector<cv::Mat> material_textures(const aiScene& ai, const fs::path& path) {
  std::vector<cv::Mat> out(ai.mNumMaterials);
  for (unsigned k = 0; k < ai.mNumMaterials; ++k) {
    aiString name;
    if (!material_texture_name(*ai.mMaterials[k], name)) continue;
    const aiTexture* t = ai.GetEmbeddedTexture(name.C_Str());
    cv::Mat image = t ? decode_embedded(*t)
                      : cv::imread((path.parent_path() / name.C_Str()).string(), kImageFlags);
    if (image.empty())
      throw InputError(path.string(), "material " + std::to_string(k),
                       std::string("texture \"") + name.C_Str() + "\" cannot be read or decoded");
    out[k] = image;
  }
  return out;
}

/// texel_bgr as 0xRRGGBB.
uint32_t texel_rgb(const cv::Mat& bgr, const Vec2f& uv) {
  const cv::Vec3b p = texel_bgr(bgr, uv.x(), uv.y());
  return (static_cast<uint32_t>(p[2]) << 16) | (static_cast<uint32_t>(p[1]) << 8) | p[0];
}

/// An image file read through `io` and decoded (8-bit BGR); empty when it is missing, over 64 MiB,
/// or cannot be decoded.
cv::Mat read_texture(Assimp::IOSystem& io, const std::string& where) {
  std::unique_ptr<Assimp::IOStream, std::function<void(Assimp::IOStream*)>> f(
      io.Open(where.c_str(), "rb"), [&io](Assimp::IOStream* s) { io.Close(s); });
  if (!f) return {};
  const size_t n = f->FileSize();
  if (n == 0 || n > (size_t{64} << 20)) return {};
  std::vector<uint8_t> bytes(n);
  if (f->Read(bytes.data(), 1, n) != n) return {};
  try {
    const cv::Mat encoded(1, static_cast<int>(n), CV_8UC1, bytes.data());
    return cv::imdecode(encoded, kImageFlags);
  } catch (const cv::Exception&) {  // e.g. over OpenCV's pixel-count limit
    return {};
  }
}

/// Each material's diffuse colour and base-colour (else diffuse) texture: embedded, or read
/// through `io` from beside `file` (a material whose texture is missing or cannot be decoded
/// keeps its colour alone).
std::vector<MaterialLook> material_looks(const aiScene& ai, Assimp::IOSystem& io,
                                         const std::string& file) {
  std::vector<MaterialLook> out(ai.mNumMaterials);
  const fs::path dir = fs::path(file).parent_path();
  for (unsigned k = 0; k < ai.mNumMaterials; ++k) {
    const aiMaterial& mat = *ai.mMaterials[k];
    aiColor3D kd(1.f, 1.f, 1.f);
    if (mat.Get(AI_MATKEY_COLOR_DIFFUSE, kd) == AI_SUCCESS) {
      const Vec3f raw(kd.r, kd.g, kd.b);
      if (raw.allFinite()) {
        const Vec3f c = raw.cwiseMax(0.f).cwiseMin(1.f);
        out[k].diffuse = srgb_to_linear_rgb(c.x(), c.y(), c.z());
      }
    }
    aiString name;
    if (!material_texture_name(mat, name)) continue;
    if (const aiTexture* t = ai.GetEmbeddedTexture(name.C_Str())) {
      out[k].texture = decode_embedded(*t);
      continue;
    }
    std::string rel = name.C_Str();
    std::replace(rel.begin(), rel.end(), '\\', '/');
    // Beside the model as named, else by its file name alone there (exports often keep the
    // author's absolute path).
    for (const fs::path& where : {dir / rel, dir / fs::path(rel).filename()}) {
      cv::Mat image = read_texture(io, where.lexically_normal().generic_string());
      if (image.empty()) continue;
      out[k].texture = std::move(image);
      break;
    }
  }
  return out;
}

}  // namespace

Scene load_mesh_assimp(const fs::path& path, std::vector<std::string>* names,
                       std::vector<int32_t>* triangle_name_index,
                       std::vector<std::string>* element_names,
                       std::vector<int32_t>* triangle_element, std::vector<int32_t>* element_parent,
                       bool keep_textures) {
  return io_detail::load_assimp(path, names, triangle_name_index, element_names, triangle_element,
                                element_parent, nullptr, keep_textures);
}

namespace {

// The body of both load_assimp forms: `file` is what the importer opens (through its IOSystem),
// `path` names the mesh in errors and is where textures are read from.
Scene load_assimp_with(Assimp::Importer& importer, const std::string& file, const fs::path& path,
                       std::vector<std::string>* names, std::vector<int32_t>* triangle_name_index,
                       std::vector<std::string>* element_names,
                       std::vector<int32_t>* triangle_element, std::vector<int32_t>* element_parent,
                       std::vector<int32_t>* triangle_texture_rgb, bool material_colors = false,
                       bool keep_textures = false) {
  // Drop point and line primitives during import; surfaces only.
  importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE,
                              aiPrimitiveType_POINT | aiPrimitiveType_LINE);
  const aiScene* ai = importer.ReadFile(
      file, aiProcess_Triangulate | aiProcess_JoinIdenticalVertices | aiProcess_SortByPType);
  if (!ai || !ai->mRootNode || (ai->mFlags & AI_SCENE_FLAGS_INCOMPLETE))
    throw InputError(path.string(), "",
                     std::string("cannot read mesh: ") + importer.GetErrorString());

  Scene scene;
  scene.id = path.stem().string();
  Walker w;
  w.ai = ai;
  w.scene = &scene;
  std::vector<MaterialLook> looks;
  if (material_colors) {
    looks = material_looks(*ai, *importer.GetIOHandler(), file);
    w.looks = &looks;
    w.want_colors = true;
  }
  for (unsigned i = 0; i < ai->mNumMeshes; ++i) {
    const aiMesh& m = *ai->mMeshes[i];
    w.want_normals |= m.HasNormals();
    w.want_colors |= m.HasVertexColors(0);
    w.want_uvs |= m.HasTextureCoords(0);
  }
  w.walk(*ai->mRootNode, aiMatrix4x4(), nullptr);

  for (size_t i = 0; i < scene.positions.size(); ++i)
    if (!scene.positions[i].allFinite())
      throw InputError(path.string(), "vertex " + std::to_string(i),
                       "coordinate is not a finite number");
  auto finite_or = [](std::vector<Vec3f>& v, const Vec3f& fallback) {
    for (auto& e : v)
      if (!e.allFinite()) e = fallback;
  };
  finite_or(scene.normals, Vec3f::Zero());
  finite_or(scene.colors, Vec3f::Ones());
  for (auto& uv : scene.uvs)
    if (!uv.allFinite()) uv = Vec2f::Zero();
  scene.triangle_object.assign(scene.triangles.size(), 0);
  if (names) *names = std::move(w.names);
  if (triangle_name_index) *triangle_name_index = std::move(w.tri_name);
  if (element_names) *element_names = std::move(w.elements);
  if (triangle_element) *triangle_element = std::move(w.tri_element);
  if (element_parent) *element_parent = std::move(w.element_parent);
  if (keep_textures && scene.uvs.size() == scene.positions.size()) {
    // A texture that cannot be read leaves the scene untextured (its geometry and names are what
    // a dataset needs; the vertex colours still draw it), rather than refusing the scene.
    std::vector<cv::Mat> images;
    try {
      images = material_textures(*ai, path);
    } catch (const std::exception&) {  // InputError, or OpenCV's own while decoding
      images.clear();
    }
    std::vector<int32_t> of_material(images.size(), -1);
    for (size_t k = 0; k < images.size(); ++k) {
      if (images[k].empty() || images[k].type() != CV_8UC3 || images[k].cols > 16384 ||
          images[k].rows > 16384)
        continue;  // left untextured: vertex colours draw it
      Texture tex;
      // The material's name (ours: the texture's), else the texture's file or "*N".
      aiString name;
      if (ai->mMaterials[k]->Get(AI_MATKEY_NAME, name) != AI_SUCCESS || name.length == 0)
        material_texture_name(*ai->mMaterials[k], name);
      tex.name = name.C_Str();
      if (!is_valid_utf8(tex.name)) tex.name = "texture_" + std::to_string(k);
      tex.width = images[k].cols;
      tex.height = images[k].rows;
      tex.rgb.reserve(static_cast<size_t>(tex.width) * static_cast<size_t>(tex.height) * 3);
      for (int y = 0; y < tex.height; ++y)
        for (int x = 0; x < tex.width; ++x) {
          const cv::Vec3b& p = images[k].at<cv::Vec3b>(y, x);
          tex.rgb.insert(tex.rgb.end(), {p[2], p[1], p[0]});
        }
      of_material[k] = static_cast<int32_t>(scene.textures.size());
      scene.textures.push_back(std::move(tex));
    }
    if (!scene.textures.empty()) {
      scene.triangle_texture.resize(scene.triangles.size());
      for (size_t t = 0; t < scene.triangles.size(); ++t)
        scene.triangle_texture[t] =
            w.tri_has_uv[t] ? of_material[static_cast<size_t>(w.tri_material[t])] : -1;
    }
  }
  if (triangle_texture_rgb) {
    const std::vector<cv::Mat> textures = material_textures(*ai, path);
    triangle_texture_rgb->assign(scene.triangles.size(), -1);
    for (size_t t = 0; t < scene.triangles.size(); ++t) {
      const cv::Mat& tex = textures[static_cast<size_t>(w.tri_material[t])];
      if (tex.empty() || scene.uvs.size() != scene.positions.size()) continue;
      Vec2f c = Vec2f::Zero();
      for (int k = 0; k < 3; ++k) c += scene.uvs[static_cast<size_t>(scene.triangles[t][k])];
      (*triangle_texture_rgb)[t] = static_cast<int32_t>(texel_rgb(tex, c / 3.f));
    }
  }
  return scene;
}

}  // namespace

Scene io_detail::load_assimp(const fs::path& path, std::vector<std::string>* names,
                             std::vector<int32_t>* triangle_name_index,
                             std::vector<std::string>* element_names,
                             std::vector<int32_t>* triangle_element,
                             std::vector<int32_t>* element_parent,
                             std::vector<int32_t>* triangle_texture_rgb, bool keep_textures) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw InputError(path.string(), "", "file not found");
  if (fs::is_directory(path, ec)) throw InputError(path.string(), "", "is a folder, not a mesh");
  Assimp::Importer importer;
  return load_assimp_with(importer, path.string(), path, names, triangle_name_index, element_names,
                          triangle_element, element_parent, triangle_texture_rgb, false,
                          keep_textures);
}

Scene io_detail::load_assimp_io(const std::string& file, std::unique_ptr<Assimp::IOSystem> io,
                                const std::string& display_name, bool material_colors) {
  Assimp::Importer importer;
  importer.SetIOHandler(io.release());  // the importer owns it from here
  return load_assimp_with(importer, file, display_name, nullptr, nullptr, nullptr, nullptr, nullptr,
                          nullptr, material_colors);
}

}  // namespace beyond
