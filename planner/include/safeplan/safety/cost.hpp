#pragma once
// The bi-objective cost of paths (paper §4.1, §4.4, §5.1.5).
//
// A cost has two objectives: the weighted clearance delta * wf of the most dangerous
// link-obstacle pair [m], to be maximised (Eq. 3 and 4, first row), and the human-awareness
// deviation [rad], to be minimised (second row). Each objective carries the two layers of
// §5.1.5: layer 1 is the worst value from the root; layer 2 follows the path while it
// escapes from a poor start (storing the best value while the objective keeps improving,
// the worst again from the first segment that makes it worse).
#include <limits>

namespace safeplan {

enum class Sense { Maximize, Minimize };

/// One objective's value along a path, with the state layer 2 needs.
struct ObjectiveValue {
  double layer1 = 0.0;   ///< worst value from the root
  double layer2 = 0.0;   ///< §5.1.5: best while escaping, then worst again
  double last = 0.0;     ///< value of the last segment folded in
  bool escaping = true;  ///< no segment has made the objective worse yet
};

struct Cost {
  ObjectiveValue clearance;  ///< weighted clearance delta * wf [m], Sense::Maximize
  ObjectiveValue awareness;  ///< gaze deviation [rad], Sense::Minimize
  int segments = 0;          ///< states or segments folded in; 0 for the empty path

  /// The cost of a single state or straight segment (Eq. 3, Eq. 4): both layers equal.
  static Cost of(double weighted_clearance, double deviation);
  /// The cost of the empty path (the root's cost): the neutral element of combine().
  static Cost identity();
  /// Algorithm 3's WorstCost(): clearance 0, deviation pi (the largest angle).
  static Cost worst();
  /// True for identity(): no segment folded in yet.
  bool empty() const { return segments == 0; }
};

/// Eq. 6, read as the componentwise *worst* (the paper writes min, but the deviation is
/// minimised, so its worst is the maximum): layer 1 only, both layers set to the result.
/// Commutative and associative; the result is never better than either argument.
Cost worstOf(const Cost& a, const Cost& b);

/// Eq. 7: the cost of a path extended by one more segment (or state) `next`, a cost made by
/// Cost::of() (only its layer-1 values are read). Layer 1 is worstOf(); layer 2 follows
/// §5.1.5 and depends on the order of the segments.
Cost extend(const Cost& path, const Cost& next);

/// Parameters of the comparison of Eq. 2.
struct CostWeights {
  double alpha_clearance = 0.7;  ///< alpha_1 >= 0
  double alpha_awareness = 0.3;  ///< alpha_2 >= 0, alpha_1 + alpha_2 = 1
  /// Eq. 2 divides by the costs; a cost of 0 (awareness fulfilled, or a grazing contact)
  /// would make it infinite or undefined. Values below these floors count as the floor:
  /// 1 mm of clearance and 1 mrad of deviation are below anything a person or the
  /// controller can tell apart.
  double clearance_floor = 1e-3;  ///< [m]
  double awareness_floor = 1e-3;  ///< [rad]
  /// A clearance is infinite when there is no obstacle; beyond this it counts as this, so
  /// that two such costs compare as equal instead of infinity / infinity.
  double clearance_ceiling = 1e3;  ///< [m]
  /// §5.1.5's tie rule: compare layer 2 when both costs share the layer-1 value. Off: layer 1
  /// only (the planner's "layer2" feature switched off).
  bool use_layer2 = true;
};

/// Eq. 2 on the values the tie rule of §5.1.5 selects for each objective: layer 1, or
/// layer 2 when both costs have the same layer-1 value. Preconditions: neither cost is
/// empty(); weights as documented.
double g(const Cost& v1, const Cost& v2, const CostWeights& weights);

/// v1 >_g v2: g(v1, v2) > g(v2, v1). Not transitive: at alpha = (0.7, 0.3) the costs
/// (clearance, deviation) a = (0.4018, 1.2491), b = (0.1676, 0.2838), c = (0.4574, 1.6378)
/// give a > b, b > c and c > a. So never use it as a sort comparator (std::sort needs a
/// strict weak ordering); pick a best element by a linear scan, or sort by scalarKey().
bool preferred(const Cost& v1, const Cost& v2, const CostWeights& weights);

/// Eq. 2 on the layer-1 values only: v1 >_g v2 without the tie rule. Used by the pruning
/// tests of the planner (heuristic rejection, fast estimation, pruning), whose optimistic
/// bounds hold for the worst values (layer 1) only: if `bound` is componentwise no worse
/// than a cost c on layer 1 and `best` is preferred over `bound` here, then it is preferred
/// over c too, because Eq. 2 is monotone in each component.
bool preferredOnLayer1(const Cost& v1, const Cost& v2, const CostWeights& weights);

/// A scalar for sorting (larger is better): g(v, reference) on layer 1, which increases
/// with the clearance and decreases with the deviation, so it orders costs strictly and
/// weakly. Used to sort candidates (Algorithm 3's Sort()); the final choice among them is
/// still made with preferred().
double scalarKey(const Cost& v, const Cost& reference, const CostWeights& weights);

}  // namespace safeplan
