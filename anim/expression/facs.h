#pragma once
// FACS action units beside the paper's five simplified AUs (docs/animation.md, "Facial
// actions"): each unit's keypoint displacement field measured on the ICT-FaceKit scans
// (anim/expression/data/facs_fields.json, made by mien_facs_derive) and scaled by a head's
// size; the emotions that feed each unit after the EMFACS prototypes (emfacs.json).
#include "anim/base/emotion.h"
#include "anim/face/character.h"

#include <array>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace mien::anim {

struct FacsActionUnit {
  std::string name;                 // "AU6"
  std::vector<std::string> shapes;  // the ICT-FaceKit shapes that make it (its README's FACS table)
};
// The kit's FACS table (ICT-FaceKit README), the units Mien measures.
const std::vector<FacsActionUnit>& kit_facs_table();

// The distance between the outer eye corners: the unit the fields are stored in.
double face_scale(const KeypointPositions& neutral);

class FacsFields {
 public:
  static FacsFields load(const std::filesystem::path& file);
  const std::map<std::string, Imath::V3f>& field(const std::string& au) const { return fields_.at(au); }

 private:
  std::map<std::string, std::map<std::string, Imath::V3f>> fields_;  // unit -> keypoint -> offset / scale
};

// Activations of the EMFACS units per basic emotion at full weight and intensity.
class Emfacs {
 public:
  static Emfacs load(const std::filesystem::path& file);
  // activation[e][au]: each basic emotion's units at full weight and intensity.
  const std::array<std::map<std::string, double>, kEmotionCount>& table() const { return table_; }

 private:
  std::array<std::map<std::string, double>, kEmotionCount> table_;
};

struct SimpleAU;
struct NeutralFace;
struct ExpressionRig;

// The gains of eqs. 14-15 and of the mouth corners that make each simplified AU move the
// paper's keypoints as far as its companion FACS unit moves them on a head (least squares over
// the keypoints each equation moves): brow_raise over the three brow points of eq. 14 (AU1+AU2),
// brow_close over the inner brows (AU4), mouth_curve over the corners (AU12); and the shares of
// the inner brow's rise the mid and outer brow take (AU1+AU2).
struct CalibratedGains {
  double mouth_curve_gain, mouth_corner_widen, brow_raise_gain, brow_mid_share, brow_outer_share;
  double brow_close_gain;
};
CalibratedGains calibrate_gains(const FacsFields& fields, const NeutralFace& face);

// Everything the expression stage reads besides Table 1's simplified AUs.
struct FacialActions {
  FacsFields fields;
  Emfacs emfacs;
  static FacialActions load_default();  // anim/expression/data/facs_fields.json, emfacs.json
};

// The FACS units of an expression beside eqs. 3-15, resolved once onto one head's keypoints:
// each simplified AU's companion unit (mouth_curve: AU12 up, AU15 down; brow_raise: AU1+AU2
// up, AU4 down; brow_close: AU4; eye_close: AU7 closing, AU5 widening; mouth_open: AU27) on
// the keypoints the equations leave still, and only in depth on those they move (the equations
// are frontal), so no motion counts twice; and the EMFACS units of the emotion weights on every
// keypoint. Units move only the keypoints the head has.
class FacialActionRig {
 public:
  FacialActionRig(const FacialActions& actions, const NeutralFace& face, const ExpressionRig& rig);
  // Adds the units to `offsets`, which holds the equations' own offsets. `jaw_free` (1 free, 0
  // held shut by the lips' hold) scales the emotions' own jaw drop (AU27 in EMFACS).
  void add(const SimpleAU& au, const EmotionWeights& weights, double intensity, double jaw_free,
           KeypointOffsets& offsets) const;

 private:
  using Field = std::vector<std::pair<std::size_t, Imath::V3f>>;  // KeypointIndex, offset at activation 1
  std::vector<Field> units_;  // in kit_facs_table() order
  std::size_t au1_, au2_, au4_, au5_, au7_, au12_, au15_, au27_;  // the companions' places in units_
  // The EMFACS units in name order, the order their motion is summed in: the place in units_,
  // and the activation per basic emotion at full weight.
  std::vector<std::pair<std::size_t, std::array<double, kEmotionCount>>> emfacs_;
  double jaw_drop_per_open_;  // AU27 activation per unit of mouth_open
};

}  // namespace mien::anim
