#include "anim/exporters/gltf_animation.h"

#include "base/temporary_file.h"
#include "anim/face/gltf_model.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <set>
#include <type_traits>

namespace mien::anim {
namespace {

using Quaternion = std::array<double, 4>;  // glTF's order: x, y, z, w

Quaternion axis_rotation(int axis, double angle) {
  Quaternion q{0, 0, 0, std::cos(angle / 2)};
  q[static_cast<std::size_t>(axis)] = std::sin(angle / 2);
  return q;
}

// The rotation a·b (b first): the Hamilton product.
Quaternion operator*(const Quaternion& a, const Quaternion& b) {
  return {a[3] * b[0] + a[0] * b[3] + a[1] * b[2] - a[2] * b[1], a[3] * b[1] - a[0] * b[2] + a[1] * b[3] + a[2] * b[0],
          a[3] * b[2] + a[0] * b[1] - a[1] * b[0] + a[2] * b[3], a[3] * b[3] - a[0] * b[0] - a[1] * b[1] - a[2] * b[2]};
}

// The pose's rotations as quaternions (performance.cpp): the eyes pitch (up positive, a
// rotation by -pitch about x) then yaw (about y); the head pitches, yaws, then rolls (about z).
Quaternion eye_rotation(double yaw, double pitch) { return axis_rotation(1, yaw) * axis_rotation(0, -pitch); }
Quaternion head_rotation(const FrameState& f) {
  return axis_rotation(2, f.head_roll) * axis_rotation(1, f.head_yaw) * axis_rotation(0, -f.head_pitch);
}

int add_accessor(tinygltf::Model& m, const void* data, std::size_t bytes, int component, int type, std::size_t count,
                 int target = 0) {
  tinygltf::Accessor a;
  a.bufferView = append_buffer_view(m, data, bytes, target);
  a.componentType = component;
  a.type = type;
  a.count = count;
  m.accessors.push_back(a);
  return static_cast<int>(m.accessors.size()) - 1;
}

int add_floats(tinygltf::Model& m, const std::vector<float>& values, int type, std::size_t count) {
  return add_accessor(m, values.data(), values.size() * sizeof(float), TINYGLTF_COMPONENT_TYPE_FLOAT, type, count);
}

// A morph target of the neutral mesh's `vertex_count` vertices that moves only `indices`
// (increasing), as a sparse accessor over zeros.
int add_sparse_target(tinygltf::Model& m, std::size_t vertex_count, const std::vector<std::uint32_t>& indices,
                      const std::vector<float>& values) {
  tinygltf::Accessor a;
  a.bufferView = -1;  // all zeros but the sparse entries
  a.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
  a.type = TINYGLTF_TYPE_VEC3;
  a.count = vertex_count;
  a.minValues = {0, 0, 0};
  a.maxValues = {0, 0, 0};
  for (std::size_t k = 0; k < values.size(); ++k) {
    a.minValues[k % 3] = std::min(a.minValues[k % 3], static_cast<double>(values[k]));
    a.maxValues[k % 3] = std::max(a.maxValues[k % 3], static_cast<double>(values[k]));
  }
  a.sparse.isSparse = true;
  a.sparse.count = static_cast<int>(indices.size());
  a.sparse.indices.byteOffset = a.sparse.values.byteOffset = 0;  // tinygltf leaves them unset
  // 16-bit indices where they reach every vertex: the ICT head's 26,719 do.
  if (vertex_count <= 65536) {
    const std::vector<std::uint16_t> narrow(indices.begin(), indices.end());
    a.sparse.indices.bufferView = append_buffer_view(m, narrow.data(), narrow.size() * 2);
    a.sparse.indices.componentType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT;
  } else {
    a.sparse.indices.bufferView = append_buffer_view(m, indices.data(), indices.size() * 4);
    a.sparse.indices.componentType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;
  }
  a.sparse.values.bufferView = append_buffer_view(m, values.data(), values.size() * sizeof(float));
  m.accessors.push_back(a);
  return static_cast<int>(m.accessors.size()) - 1;
}

// A basis of the shot's keypoint offsets (one row per frame, x y z per keypoint): orthonormal
// vectors found by pivoted Gram-Schmidt (each takes the frame the basis so far reproduces worst)
// until every frame's offsets are reproduced within `tolerance` metres at every keypoint, and
// each frame's coefficients. DFFD's weights of a vertex are convex (eq. 1's Sibson coordinates
// sum to at most 1, the regions' shares to 1), so no vertex of the skin then moves more than
// `tolerance` off its pose.
struct OffsetBasis {
  std::vector<std::vector<double>> vectors;
  std::vector<std::vector<double>> coefficients;  // per frame, per vector
};

double keypoint_error(const std::vector<double>& residual) {
  double worst = 0;
  for (std::size_t k = 0; k + 2 < residual.size(); k += 3)
    worst = std::max(worst, std::sqrt(residual[k] * residual[k] + residual[k + 1] * residual[k + 1] +
                                      residual[k + 2] * residual[k + 2]));
  return worst;
}

double dot(const std::vector<double>& a, const std::vector<double>& b) {
  double sum = 0;
  for (std::size_t i = 0; i < a.size(); ++i) sum += a[i] * b[i];
  return sum;
}

void subtract_projection(const std::vector<double>& unit, std::vector<double>& x) {
  const double d = dot(unit, x);
  for (std::size_t i = 0; i < x.size(); ++i) x[i] -= d * unit[i];
}

OffsetBasis offset_basis(const std::vector<std::vector<double>>& offsets, double tolerance) {
  OffsetBasis basis;
  std::vector<std::vector<double>> residual = offsets;
  for (;;) {
    std::size_t worst = 0;
    double worst_error = 0;
    for (std::size_t f = 0; f < residual.size(); ++f)
      if (const double e = keypoint_error(residual[f]); e > worst_error) worst = f, worst_error = e;
    if (worst_error <= tolerance) break;
    std::vector<double> q = residual[worst];
    for (const std::vector<double>& b : basis.vectors) subtract_projection(b, q);  // again, for rounding
    const double norm = std::sqrt(dot(q, q));
    for (double& x : q) x /= norm;
    for (std::vector<double>& r : residual) subtract_projection(q, r);
    basis.vectors.push_back(std::move(q));
  }
  for (const std::vector<double>& x : offsets) {
    std::vector<double> c;
    for (const std::vector<double>& b : basis.vectors) c.push_back(dot(b, x));
    basis.coefficients.push_back(std::move(c));
  }
  return basis;
}

// 1 µm: a tenth of the 0.01 mm a frame of the file may differ from its pose.
constexpr double kBasisTolerance = 1e-6;

// The pose's rigid motions after DFFD: the jaw's set about its hinge, each eyeball about its
// pivot (performance.h). Later sets override earlier ones, as the pose applies them.
struct RigidPart {
  std::string name;
  Imath::V3f pivot;
  const std::vector<int>* vertices;
};

std::vector<RigidPart> rigid_parts(const Character& c, const FaceAnimator& animator) {
  std::vector<RigidPart> parts;
  if (animator.jaw() && c.vertex_sets.contains("jaw")) parts.push_back({"jaw", animator.jaw()->pivot(), &c.vertex_sets.at("jaw")});
  if (animator.eyes())
    for (const char* side : {"l", "r"})
      parts.push_back({std::string("eye_") + side, c.pivots.at(std::string("eye_") + side),
                       &c.vertex_sets.at(std::string("eyeball_") + side)});
  return parts;
}

tinygltf::Node joint_node(const std::string& name, const Imath::V3f& translation) {
  tinygltf::Node n;
  n.name = name;
  n.translation = {translation.x, translation.y, translation.z};
  return n;
}

std::vector<float> translation_matrix(const Imath::V3f& t) {  // column-major
  return {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, t.x, t.y, t.z, 1};
}

}  // namespace

void write_animated_glb(const Character& c, const FaceAnimator& animator, const Timeline& timeline,
                        const std::string& audio_uri, const std::filesystem::path& file) {
  // With the kit's texture coordinates (TEXCOORD_0): a UV seam's vertex has a copy per side
  // after the character's vertices, and each copy carries its vertex's morphs, skin and normal.
  tinygltf::Model m = character_gltf_model(c, true);
  m.asset.generator = "mien animate";
  const std::size_t n = c.positions.size(), frames = timeline.frames.size();
  const std::vector<int> source = gltf_vertex_sources(c);
  const std::size_t gltf_vertices = source.size();
  // Per-vertex data of the character's vertices, `width` values each, for every glTF vertex.
  const auto per_gltf_vertex = [&](const auto& values, std::size_t width) {
    std::remove_cvref_t<decltype(values)> out(values.begin(), values.end());
    for (std::size_t g = n; g < gltf_vertices; ++g)
      for (std::size_t k = 0; k < width; ++k) out.push_back(values[width * static_cast<std::size_t>(source[g]) + k]);
    return out;
  };
  // A sparse target's entries (character vertices, increasing) with the seams' copies after them.
  const auto add_target = [&](std::vector<std::uint32_t> indices, std::vector<float> values) {
    std::vector<int> entry(n, -1);
    for (std::size_t k = 0; k < indices.size(); ++k) entry[indices[k]] = static_cast<int>(k);
    for (std::size_t g = n; g < gltf_vertices; ++g)
      if (const int k = entry[static_cast<std::size_t>(source[g])]; k >= 0) {
        indices.push_back(static_cast<std::uint32_t>(g));
        for (int a = 0; a < 3; ++a) values.push_back(values[3 * static_cast<std::size_t>(k) + static_cast<std::size_t>(a)]);
      }
    return add_sparse_target(m, gltf_vertices, indices, values);
  };

  // Which rigid part (if any) moves each vertex, and the head's weight on it.
  const std::vector<RigidPart> parts = rigid_parts(c, animator);
  std::vector<int> part_of(n, -1);
  for (std::size_t p = 0; p < parts.size(); ++p)
    for (int v : *parts[p].vertices) part_of[static_cast<std::size_t>(v)] = static_cast<int>(p);
  std::vector<float> head_weight(n, 0.0f);
  for (const auto& [v, w] : animator.head().moving()) head_weight[static_cast<std::size_t>(v)] = w;

  // Morph targets: DFFD is linear in the keypoint offsets (eq. 1), so a basis of the shot's
  // offsets gives a basis of its skin motion. A target per basis vector and sign, scaled to the
  // largest coefficient of that sign so the weights lie in [0, 1] (Blender clamps a shape key to
  // its slider range, 0 to 1 on import).
  const KeypointIndex& index = animator.deformer().keypoints();
  std::vector<std::size_t> keypoints;  // those a region moves, by index
  std::set<std::size_t> seen;
  for (const Character::Region& r : c.regions)
    for (const std::string& k : r.keypoints)
      if (seen.insert(index.of(k)).second) keypoints.push_back(index.of(k));
  std::vector<std::vector<double>> offsets(frames, std::vector<double>(3 * keypoints.size(), 0.0));
  for (std::size_t f = 0; f < frames; ++f) {
    const KeypointOffsets frame = animator.skin_offsets(timeline.frames[f]);
    for (std::size_t k = 0; k < keypoints.size(); ++k)
      for (std::size_t a = 0; a < 3; ++a) offsets[f][3 * k + a] = frame[keypoints[k]][static_cast<int>(a)];
  }
  const OffsetBasis basis = offset_basis(offsets, kBasisTolerance);
  std::vector<int> targets;
  tinygltf::Value::Array target_names;
  std::vector<std::vector<float>> target_weights;  // per target, per frame
  std::vector<Imath::V3f> moved;
  for (std::size_t j = 0; j < basis.vectors.size(); ++j)
    for (const double sign : {1.0, -1.0}) {
      std::vector<float> weights(frames, 0.0f);
      double largest = 0;
      for (std::size_t f = 0; f < frames; ++f) largest = std::max(largest, sign * basis.coefficients[f][j]);
      if (largest == 0) continue;
      for (std::size_t f = 0; f < frames; ++f)
        weights[f] = static_cast<float>(std::max(0.0, sign * basis.coefficients[f][j]) / largest);
      KeypointOffsets offset(index.size());
      for (std::size_t k = 0; k < keypoints.size(); ++k)
        offset.set(keypoints[k], Imath::V3f(Imath::V3d(basis.vectors[j][3 * k], basis.vectors[j][3 * k + 1],
                                                     basis.vectors[j][3 * k + 2]) * (sign * largest)));
      animator.deformer().deform(offset, moved);
      std::vector<std::uint32_t> indices;
      std::vector<float> values;
      for (std::size_t v = 0; v < n; ++v) {
        const Imath::V3f d = moved[v] - c.positions[v];
        if (part_of[v] >= 0 || d == Imath::V3f(0.0f)) continue;  // still, or moved rigidly instead
        indices.push_back(static_cast<std::uint32_t>(v));
        values.insert(values.end(), {d.x, d.y, d.z});
      }
      if (indices.empty()) continue;
      targets.push_back(add_target(std::move(indices), std::move(values)));
      target_names.emplace_back("offsets_" + std::to_string(j + 1) + (sign > 0 ? "+" : "-"));
      target_weights.push_back(std::move(weights));
    }

  // The lids' seal (LidSeal): measured on each frame's pose, so a basis of the shot's seal
  // offsets (over the skin vertices it may move, x y z each), as for the keypoint offsets: every
  // frame's seal is then reproduced within the basis' tolerance at every vertex.
  if (animator.lid_seal()) {
    std::vector<int> sealed;  // the seal's vertices the skin carries (not a rigid part's)
    for (int v : animator.lid_seal()->vertices())
      if (part_of[static_cast<std::size_t>(v)] < 0) sealed.push_back(v);
    std::vector<std::vector<double>> seal(frames, std::vector<double>(3 * sealed.size(), 0.0));
    for (std::size_t f = 0; f < frames; ++f) {
      std::size_t k = 0;
      for (const auto& [v, d] : animator.lid_seal_offsets(timeline.frames[f])) {
        while (k < sealed.size() && sealed[k] < v) ++k;
        if (k == sealed.size() || sealed[k] != v) continue;
        for (int a = 0; a < 3; ++a) seal[f][3 * k + static_cast<std::size_t>(a)] = d[a];
      }
    }
    const OffsetBasis seal_basis = offset_basis(seal, kBasisTolerance);
    for (std::size_t j = 0; j < seal_basis.vectors.size(); ++j)
      for (const double sign : {1.0, -1.0}) {
        double largest = 0;
        for (std::size_t f = 0; f < frames; ++f) largest = std::max(largest, sign * seal_basis.coefficients[f][j]);
        if (largest == 0) continue;
        std::vector<std::uint32_t> indices;
        std::vector<float> values;
        for (std::size_t k = 0; k < sealed.size(); ++k) {
          const Imath::V3f d(Imath::V3d(seal_basis.vectors[j][3 * k], seal_basis.vectors[j][3 * k + 1], seal_basis.vectors[j][3 * k + 2]) *
                             (sign * largest));
          if (d == Imath::V3f(0.0f)) continue;
          indices.push_back(static_cast<std::uint32_t>(sealed[k]));
          values.insert(values.end(), {d.x, d.y, d.z});
        }
        if (indices.empty()) continue;
        std::vector<float> weights(frames);
        for (std::size_t f = 0; f < frames; ++f)
          weights[f] = static_cast<float>(std::max(0.0, sign * seal_basis.coefficients[f][j]) / largest);
        targets.push_back(add_target(std::move(indices), std::move(values)));
        target_names.emplace_back("lid_seal_" + std::to_string(j + 1) + (sign > 0 ? "+" : "-"));
        target_weights.push_back(std::move(weights));
      }
  }

  // The tongue's gestures (Tongue::motion): each of its vertices moves by its two weights times
  // the tip's raise and the body's lowering, made after the jaw. So each translation's x, y and z
  // per unit weight is a target, per sign; for the vertices the jaw joint carries the translation
  // is taken back through the jaw's rotation, since glTF morphs a vertex before it skins it.
  std::vector<double> jaw_angles;
  if (animator.jaw())
    for (const FrameState& f : timeline.frames) jaw_angles.push_back(animator.jaw_angle(f));
  if (animator.tongue()) {
    const auto jaw_part = std::find_if(parts.begin(), parts.end(), [](const RigidPart& p) { return p.name == "jaw"; });
    const int jaw = jaw_part == parts.end() ? -1 : static_cast<int>(jaw_part - parts.begin());
    std::vector<Tongue::Motion> motions;
    for (const FrameState& f : timeline.frames) motions.push_back(animator.tongue_motion(f));
    std::vector<Tongue::Weight> weights = animator.tongue()->weights();
    std::sort(weights.begin(), weights.end(), [](const auto& a, const auto& b) { return a.vertex < b.vertex; });
    for (const bool carried : {true, false}) {
      const auto unrotated = [&](const Imath::V3f& d, std::size_t f) {  // by the jaw joint's x rotation
        if (!carried) return d;
        const double a = jaw_angles[f];
        return Imath::V3f(d.x, static_cast<float>(d.y * std::cos(a) + d.z * std::sin(a)),
                          static_cast<float>(-d.y * std::sin(a) + d.z * std::cos(a)));
      };
      for (const bool tip : {true, false})
        for (int axis = 0; axis < 3; ++axis)
          for (const double sign : {1.0, -1.0}) {
            std::vector<float> coefficient(frames);
            double largest = 0;
            for (std::size_t f = 0; f < frames; ++f) {
              coefficient[f] = unrotated(tip ? motions[f].raise : motions[f].lower, f)[axis];
              largest = std::max(largest, sign * coefficient[f]);
            }
            if (largest == 0) continue;
            std::vector<std::uint32_t> indices;
            std::vector<float> values;
            for (const Tongue::Weight& w : weights) {
              const int part = part_of[static_cast<std::size_t>(w.vertex)];
              const float share = tip ? w.tip : w.body;
              if ((carried ? part != jaw || jaw < 0 : part >= 0) || share == 0) continue;
              Imath::V3f d(0.0f);
              d[axis] = static_cast<float>(share * sign * largest);
              indices.push_back(static_cast<std::uint32_t>(w.vertex));
              values.insert(values.end(), {d.x, d.y, d.z});
            }
            if (indices.empty()) continue;
            std::vector<float> frame_weights(frames);
            for (std::size_t f = 0; f < frames; ++f)
              frame_weights[f] = static_cast<float>(std::max(0.0, sign * coefficient[f]) / largest);
            targets.push_back(add_target(std::move(indices), std::move(values)));
            target_names.emplace_back(std::string("tongue_") + (tip ? "tip_" : "body_") + "xyz"[axis] +
                                      (sign > 0 ? "+" : "-") + (carried ? "" : "_still"));
            target_weights.push_back(std::move(frame_weights));
          }
    }
  }

  // The skin: a root joint at the base of the neck that never moves, the head under it, and each
  // rigid part under the head (and under the root too where the neck's blend leaves some of a
  // part's vertices partly still).
  const Imath::V3f head_pivot = animator.head().pivot();
  const int root = static_cast<int>(m.nodes.size());
  m.nodes.push_back(joint_node("neck", Imath::V3f(0.0f)));
  m.nodes.push_back(joint_node("head", head_pivot));
  m.nodes[static_cast<std::size_t>(root)].children = {root + 1};
  std::vector<int> joints = {root, root + 1};
  std::vector<Imath::V3f> joint_pivots = {Imath::V3f(0.0f), head_pivot};
  struct PartJoints {
    int under_head, under_root;  // joint indices; under_root -1 when not needed
  };
  std::vector<PartJoints> part_joints;
  for (std::size_t p = 0; p < parts.size(); ++p) {
    bool partly_still = false;
    for (int v : *parts[p].vertices) partly_still |= head_weight[static_cast<std::size_t>(v)] < 1.0f;
    PartJoints pj{static_cast<int>(joints.size()), -1};
    m.nodes[static_cast<std::size_t>(root) + 1].children.push_back(static_cast<int>(m.nodes.size()));
    joints.push_back(static_cast<int>(m.nodes.size()));
    joint_pivots.push_back(parts[p].pivot);
    m.nodes.push_back(joint_node(parts[p].name, parts[p].pivot - head_pivot));
    if (partly_still) {
      pj.under_root = static_cast<int>(joints.size());
      m.nodes[static_cast<std::size_t>(root)].children.push_back(static_cast<int>(m.nodes.size()));
      joints.push_back(static_cast<int>(m.nodes.size()));
      joint_pivots.push_back(parts[p].pivot);
      m.nodes.push_back(joint_node(parts[p].name + ".neck", parts[p].pivot));
    }
    part_joints.push_back(pj);
  }
  std::vector<std::uint16_t> vertex_joints(4 * n, 0);
  std::vector<float> vertex_weights(4 * n, 0.0f);
  for (std::size_t v = 0; v < n; ++v) {
    const float w = head_weight[v];
    const int p = part_of[v];
    const int moving = p < 0 ? 1 : part_joints[static_cast<std::size_t>(p)].under_head;
    const int still = p < 0 ? 0 : part_joints[static_cast<std::size_t>(p)].under_root;
    vertex_joints[4 * v] = static_cast<std::uint16_t>(moving);
    vertex_weights[4 * v] = w;
    if (w < 1.0f) {
      vertex_joints[4 * v + 1] = static_cast<std::uint16_t>(still);
      vertex_weights[4 * v + 1] = 1.0f - w;
    }
  }
  vertex_joints = per_gltf_vertex(vertex_joints, 4);
  vertex_weights = per_gltf_vertex(vertex_weights, 4);
  const int joints_accessor = add_accessor(m, vertex_joints.data(), vertex_joints.size() * 2,
                                           TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT, TINYGLTF_TYPE_VEC4, gltf_vertices,
                                           TINYGLTF_TARGET_ARRAY_BUFFER);
  const int weights_accessor = add_accessor(m, vertex_weights.data(), vertex_weights.size() * sizeof(float),
                                            TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC4, gltf_vertices,
                                            TINYGLTF_TARGET_ARRAY_BUFFER);
  std::vector<float> inverse_binds;
  for (const Imath::V3f& pivot : joint_pivots) {
    const std::vector<float> t = translation_matrix(-pivot);
    inverse_binds.insert(inverse_binds.end(), t.begin(), t.end());
  }
  tinygltf::Skin skin;
  skin.name = "character";
  skin.joints = joints;
  skin.skeleton = root;
  skin.inverseBindMatrices = add_floats(m, inverse_binds, TINYGLTF_TYPE_MAT4, joints.size());
  m.skins.push_back(skin);

  // The neutral mesh's normals, so importers shade it smooth as the renderer does.
  std::vector<float> normals;
  for (const Imath::V3f& normal : vertex_normals(c)) normals.insert(normals.end(), {normal.x, normal.y, normal.z});
  normals = per_gltf_vertex(normals, 3);
  const int normals_accessor = add_accessor(m, normals.data(), normals.size() * sizeof(float),
                                            TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3, gltf_vertices,
                                            TINYGLTF_TARGET_ARRAY_BUFFER);
  tinygltf::Mesh& mesh = m.meshes[0];
  for (tinygltf::Primitive& primitive : mesh.primitives) {
    primitive.attributes["NORMAL"] = normals_accessor;
    primitive.attributes["JOINTS_0"] = joints_accessor;
    primitive.attributes["WEIGHTS_0"] = weights_accessor;
    for (int t : targets) primitive.targets.push_back({{"POSITION", t}});
  }
  mesh.weights.assign(targets.size(), 0.0);
  mesh.extras = tinygltf::Value(tinygltf::Value::Object{{"targetNames", tinygltf::Value(target_names)}});
  m.nodes[0].skin = 0;
  m.scenes[0].nodes.push_back(root);

  // The animation: every frame of the shot a key, at its time.
  tinygltf::Animation animation;
  animation.name = timeline.shot;
  std::vector<float> times(frames);
  for (std::size_t f = 0; f < frames; ++f) times[f] = static_cast<float>(timeline.frames[f].t);
  const int input = add_floats(m, times, TINYGLTF_TYPE_SCALAR, frames);
  m.accessors[static_cast<std::size_t>(input)].minValues = {times.front()};
  m.accessors[static_cast<std::size_t>(input)].maxValues = {times.back()};
  const auto channel = [&](int node, const char* path, const std::vector<float>& values, int type) {
    tinygltf::AnimationSampler sampler;
    sampler.input = input;
    sampler.output = add_floats(m, values, type, type == TINYGLTF_TYPE_SCALAR ? values.size() : frames);
    sampler.interpolation = "LINEAR";
    animation.samplers.push_back(sampler);
    tinygltf::AnimationChannel ch;
    ch.sampler = static_cast<int>(animation.samplers.size()) - 1;
    ch.target_node = node;
    ch.target_path = path;
    animation.channels.push_back(ch);
  };
  if (!targets.empty()) {
    std::vector<float> weights;
    weights.reserve(frames * targets.size());
    for (std::size_t f = 0; f < frames; ++f)
      for (const std::vector<float>& w : target_weights) weights.push_back(w[f]);
    channel(0, "weights", weights, TINYGLTF_TYPE_SCALAR);
  }
  const auto rotations = [&](const auto& rotation) {
    std::vector<float> values;
    for (const FrameState& f : timeline.frames)
      for (double q : rotation(f)) values.push_back(static_cast<float>(q));
    return values;
  };
  channel(root + 1, "rotation", rotations(head_rotation), TINYGLTF_TYPE_VEC4);
  for (std::size_t p = 0; p < parts.size(); ++p) {
    const bool jaw = parts[p].name == "jaw";
    const std::size_t side = parts[p].name == "eye_l" ? 0 : 1;  // kFaceSides order, for an eye
    const std::vector<float> rotation = rotations([&](const FrameState& f) {
      if (jaw) return axis_rotation(0, jaw_angles[static_cast<std::size_t>(&f - timeline.frames.data())]);
      const GazeDirection eye = animator.eye_turns(f)[side];  // each eye its own: they converge
      return eye_rotation(eye.yaw, eye.pitch);
    });
    for (const int joint : {part_joints[p].under_head, part_joints[p].under_root}) {
      if (joint < 0) continue;
      const int node = joints[static_cast<std::size_t>(joint)];
      channel(node, "rotation", rotation, TINYGLTF_TYPE_VEC4);
      if (!jaw) continue;
      // The jaw slides forward on wide openings (Jaw::carry).
      const Imath::V3f rest(static_cast<float>(m.nodes[static_cast<std::size_t>(node)].translation[0]),
                            static_cast<float>(m.nodes[static_cast<std::size_t>(node)].translation[1]),
                            static_cast<float>(m.nodes[static_cast<std::size_t>(node)].translation[2]));
      std::vector<float> slide;
      for (const double angle : jaw_angles)
        slide.insert(slide.end(), {rest.x, rest.y, rest.z + static_cast<float>(animator.jaw()->forward_m(angle))});
      channel(node, "translation", slide, TINYGLTF_TYPE_VEC3);
    }
  }
  m.animations.push_back(animation);

  // What the shot is, and where its sound lies in time.
  tinygltf::Value::Object audio{{"uri", tinygltf::Value(audio_uri)},
                                {"start", tinygltf::Value(0.0)},
                                {"end", tinygltf::Value(timeline.duration)}};
  tinygltf::Value::Object shot{{"shot", tinygltf::Value(timeline.shot)},
                               {"fps", tinygltf::Value(timeline.fps)},
                               {"frame_count", tinygltf::Value(static_cast<int>(frames))},
                               {"first_frame", tinygltf::Value(1)},
                               {"audio", tinygltf::Value(audio)}};
  m.scenes[0].extras = tinygltf::Value(tinygltf::Value::Object{{"mien", tinygltf::Value(shot)}});

  write_file_atomically(file, [&](std::ofstream& out) {
    tinygltf::TinyGLTF writer;
    if (!writer.WriteGltfSceneToStream(&m, out, false, true))
      throw std::runtime_error(file.string() + ": cannot write the glTF binary");
  });
}

}  // namespace mien::anim
