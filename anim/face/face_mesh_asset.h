#pragma once
// Reads MediaPipe's canonical face mesh out of the installed @mediapipe/face_mesh npm package.
// The mesh is geometry_pipeline_metadata_landmarks.binarypb, packed inside
// face_mesh_solution_packed_assets.data at the byte range that
// face_mesh_solution_packed_assets_loader.js names. The protobuf is read with a small
// wire-format reader (no protobuf dependency).
#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include <Imath/ImathVec.h>

namespace mien::anim {

// One file's byte range [start, end) inside the packed .data file.
struct PackedRange {
  std::uint64_t start = 0;
  std::uint64_t end = 0;
};

// Finds {"filename": "...<filename_suffix>", "start": N, "end": M} in the loader's text.
// Throws InputError(loader_name, line, ...) when it is not there.
PackedRange find_packed_range(std::string_view loader_js, std::string_view filename_suffix,
                              const std::string& loader_name = "loader.js");

// The canonical mesh as stored: MediaPipe units (centimetres), y up, face towards +z,
// counter-clockwise triangles seen from outside.
struct FaceMeshAsset {
  std::vector<Imath::V3f> positions;  // cm
  std::vector<Imath::V2f> uvs;
  std::vector<std::array<int, 3>> triangles;
  std::uint32_t vertex_type = 0;     // 0 = VERTEX_PT (x,y,z,u,v)
  std::uint32_t primitive_type = 0;  // 0 = TRIANGLE
};

// Parses a serialized mediapipe.face_geometry.GeometryPipelineMetadata (field 2 of
// Environment is not involved: the file is the metadata message itself):
//   GeometryPipelineMetadata { 1: Mesh3d canonical_mesh; 2: procrustes_landmark_basis; 3: input_source }
//   Mesh3d { 1: vertex_type; 2: primitive_type; 3: repeated float vertex_buffer;
//            4: repeated uint32 index_buffer }   (repeated fields packed or not)
// Throws InputError(name, 0, ...) on malformed bytes or an unexpected vertex/primitive type.
FaceMeshAsset parse_geometry_pipeline_metadata(std::string_view bytes,
                                               const std::string& name = "binarypb");

// Reads the asset from an installed package directory (MIEN_FACE_MESH_DIR).
FaceMeshAsset read_face_mesh_asset(const std::filesystem::path& package_dir);

inline constexpr std::string_view kFaceMeshMetadataFile =
    "geometry_pipeline_metadata_landmarks.binarypb";

}  // namespace mien::anim
