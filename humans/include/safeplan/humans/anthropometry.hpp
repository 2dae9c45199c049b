#pragma once
// Body proportions of the human model, as fractions of the standing height H.
//
// Lengths and heights: Drillis & Contini (1966), "Body segment parameters", as tabulated in
// D. A. Winter, *Biomechanics and Motor Control of Human Movement*, 4th ed., Wiley 2009,
// fig. 4.1 ("Body segment lengths expressed as a fraction of body height H"). Heights are
// above the floor.
//
// Radii: the table gives lengths and breadths, not girths, so the radii are the project's
// own choice, stated here once. Every one errs on the large side: the model is an obstacle
// for a robot, and a part drawn too big only costs clearance, a part drawn too small costs
// safety.
namespace safeplan::humans::anthropometry {

// --- Winter fig. 4.1 (Drillis & Contini) ---
inline constexpr double kEyeHeight = 0.936;       ///< eye level
inline constexpr double kChinHeight = 0.870;      ///< chin
inline constexpr double kShoulderHeight = 0.818;  ///< shoulder (acromion)
inline constexpr double kHipHeight = 0.530;       ///< hip (greater trochanter)
inline constexpr double kKneeHeight = 0.285;      ///< knee
inline constexpr double kAnkleHeight = 0.039;     ///< ankle
inline constexpr double kHeadHeight = 0.130;      ///< top of the head to the chin
inline constexpr double kShoulderWidth = 0.259;   ///< across both shoulders
inline constexpr double kHipWidth = 0.191;        ///< across both hips
inline constexpr double kUpperArmLength = 0.186;  ///< shoulder to elbow
inline constexpr double kForearmLength = 0.146;   ///< elbow to wrist
inline constexpr double kHandLength = 0.108;      ///< wrist to fingertip
inline constexpr double kThighLength = 0.245;     ///< hip to knee (= 0.530 - 0.285)
inline constexpr double kShankLength = 0.246;     ///< knee to ankle (= 0.285 - 0.039)

// --- Radii (project's choice, see above) ---
/// Head sphere: half the head height, so the sphere spans chin to crown exactly. Its centre,
/// 1 - 0.065 = 0.935 H, is eye level (0.936 H) to 0.001 H, which is why the head centre also
/// serves as the origin of the gaze.
inline constexpr double kHeadRadius = kHeadHeight / 2.0;
/// Torso capsule: half the hip width, so it is as broad as the pelvis. A capsule is round:
/// the torso's depth (about 0.13 H) is over-covered by about 0.03 H in front and behind.
inline constexpr double kTorsoRadius = kHipWidth / 2.0;
/// Limb capsules: girth / (2 pi) of typical adult girths at H = 1.75 m (upper arm 30 cm,
/// forearm with hand 26 cm, thigh 55 cm, calf 37 cm), rounded up, and scaled with H.
inline constexpr double kUpperArmRadius = 0.027;
inline constexpr double kLowerArmRadius = 0.024;
inline constexpr double kUpperLegRadius = 0.050;
inline constexpr double kLowerLegRadius = 0.034;

// --- Derived joint positions ---
/// Shoulder joints sit one upper-arm radius inside half the shoulder width, so that the
/// hanging arms' outer surfaces are the shoulder width apart (0.1025 H from the midline,
/// 18 cm at 1.75 m, about where the glenohumeral joints are).
inline constexpr double kShoulderJointOffset = kShoulderWidth / 2.0 - kUpperArmRadius;
/// Hip joints likewise one thigh radius inside half the hip width (0.0455 H, 8 cm at 1.75 m).
inline constexpr double kHipJointOffset = kHipWidth / 2.0 - kUpperLegRadius;
/// Head centre height (crown at H, see kHeadRadius).
inline constexpr double kHeadCentreHeight = 1.0 - kHeadRadius;

// The table's segment lengths and its landmark heights must agree (the legs are built from
// the heights, the tests check the lengths).
static_assert(kHipHeight - kKneeHeight - kThighLength < 1e-12 && kThighLength - (kHipHeight - kKneeHeight) < 1e-12);
static_assert(kKneeHeight - kAnkleHeight - kShankLength < 1e-12 && kShankLength - (kKneeHeight - kAnkleHeight) < 1e-12);
// The torso's round top closes at the chin (see build_human.cpp): it needs room above the hips.
static_assert(kChinHeight - kTorsoRadius > kHipHeight);

}  // namespace safeplan::humans::anthropometry
