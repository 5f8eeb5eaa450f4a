// aegsbfn/network/gaussian_softmax_network.hpp - the Gaussian softmax basis
// function network (GSBFN) whose units can be added and removed at run time.
//
// For a state s the network computes, for its N units (paper eqs. 8-9),
//   a_i(s) = exp(-1/2 || M (s - c_i) ||^2)        un-normalized activation
//   b_i(s) = a_i(s) / sum_l a_l(s)                 normalized basis
//   y(s)   = W^T b(s)                              output, W is N x OutDim
// The normalization is done in the log domain (log-sum-exp with the largest
// log a_i as shift), so b stays exact when every a_i underflows: far from all
// centres the unit nearest in M-scaled distance takes b ~ 1, as the formula
// says, and no epsilon is ever added to the denominator.
//
// The unit table keeps everything that belongs to a unit together: its
// centre c_i, its output weights (row i of W), an eligibility trace per
// output, the activation trace xi_i and age psi_i that AE-GSBFN uses, and a
// unique id. removeUnit() moves the last unit into the hole, so removal is
// O(StateDim + OutDim) and every per-unit array stays consistent.
//
// evaluate() writes into a Workspace made once by makeWorkspace(); on fixed
// dimensions it allocates no heap memory (capacity grows only in addUnit).
//
// Thread safety: evaluate() is const and may run concurrently with other
// evaluate() calls, each with its own Workspace; any mutation (addUnit,
// removeUnit, weight updates) needs exclusive access.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <utility>

#include <Eigen/Core>

#include "aegsbfn/core/assert.hpp"
#include "aegsbfn/core/dimension.hpp"
#include "aegsbfn/core/error.hpp"
#include "aegsbfn/core/types.hpp"
#include "aegsbfn/network/detail/shifted_exp.hpp"
#include "aegsbfn/network/shape_matrix.hpp"

namespace aegsbfn {

/// Capacity settings of a GaussianSoftmaxNetwork (the same for every
/// dimension and scalar type).
struct GaussianSoftmaxNetworkParams {
  /// Hard cap on the number of units; an allocation beyond it is refused
  /// and counted (refusedAllocations()).
  Index maxUnits = 100000;
  /// Unit slots reserved at construction (capacity then doubles as needed).
  Index initialCapacity = 128;
};

/// @tparam StateDim dimension of the state s (fixed > 0, or Dynamic).
/// @tparam OutDim number of outputs (1 for a critic, the action dimension for
///         an actor; fixed > 0, or Dynamic).
/// @tparam Scalar float or double.
template <int StateDim, int OutDim, class Scalar = double>
class GaussianSoftmaxNetwork {
  static_assert(isValidDimension<StateDim>,
                "GaussianSoftmaxNetwork: StateDim must be > 0 or aegsbfn::Dynamic");
  static_assert(isValidDimension<OutDim>,
                "GaussianSoftmaxNetwork: OutDim must be > 0 or aegsbfn::Dynamic");
  static_assert(std::is_floating_point_v<Scalar>,
                "GaussianSoftmaxNetwork: Scalar must be float or double");

 public:
  static constexpr int StateDimAtCompileTime = StateDim;
  static constexpr int OutDimAtCompileTime = OutDim;
  using ScalarType = Scalar;
  using StateVector = Vector<Scalar, StateDim>;
  using OutputVector = Vector<Scalar, OutDim>;
  using Shape = ShapeMatrix<StateDim, Scalar>;
  /// Centres, one column per unit slot (capacity columns, the first N used).
  using CentreMatrix = Eigen::Matrix<Scalar, StateDim, Eigen::Dynamic>;
  /// Weights or eligibility traces, one row per unit slot.
  using WeightMatrix = Eigen::Matrix<Scalar, Eigen::Dynamic, OutDim>;
  using UnitVector = VectorX<Scalar>;

  using Params = GaussianSoftmaxNetworkParams;

  /// Per-evaluation buffers. Make one with makeWorkspace() before the loop.
  class Workspace {
   public:
    /// log a_i(s) for i < units(), entries beyond are unused.
    [[nodiscard]] auto logActivations() const { return logActivation_.head(units_); }
    /// a_i(s) (may underflow to 0 far from every centre).
    [[nodiscard]] auto activations() const { return activation_.head(units_); }
    /// b_i(s), summing to 1 when units() > 0.
    [[nodiscard]] auto basis() const { return basis_.head(units_); }
    /// y(s) = W^T b(s); zero for an empty network.
    [[nodiscard]] const OutputVector& output() const noexcept { return output_; }
    /// max_i log a_i(s); -inf for an empty network.
    [[nodiscard]] Scalar maxLogActivation() const noexcept { return maxLogActivation_; }
    /// max_i a_i(s) (0 for an empty network or on underflow).
    [[nodiscard]] Scalar maxActivation() const noexcept { return std::exp(maxLogActivation_); }
    /// Index of the unit with the largest activation, -1 if empty.
    [[nodiscard]] Index nearestUnit() const noexcept { return nearest_; }
    /// Number of units when evaluated.
    [[nodiscard]] Index units() const noexcept { return units_; }
    /// The network's generation when evaluated (see GaussianSoftmaxNetwork::generation()).
    [[nodiscard]] std::uint64_t generation() const noexcept { return generation_; }

   private:
    friend class GaussianSoftmaxNetwork;
    Workspace(Index stateDim, Index outDim, Index capacity)
        : scaledState_(stateDim),
          logActivation_(capacity),
          activation_(capacity),
          basis_(capacity),
          output_(OutputVector::Zero(outDim)) {}

    void reserve(Index capacity) {
      if (logActivation_.size() < capacity) {
        logActivation_.resize(capacity);
        activation_.resize(capacity);
        basis_.resize(capacity);
      }
    }

    StateVector scaledState_;
    UnitVector logActivation_;
    UnitVector activation_;
    UnitVector basis_;
    OutputVector output_;
    Scalar maxLogActivation_ = -std::numeric_limits<Scalar>::infinity();
    Index nearest_ = -1;
    Index units_ = 0;
    std::uint64_t generation_ = 0;
  };

  /// @param shape the shape matrix M (its dimension is the state dimension).
  /// @param outDim number of outputs; must equal OutDim when that is fixed.
  /// @param params capacity settings.
  explicit GaussianSoftmaxNetwork(Shape shape, Index outDim = (OutDim > 0 ? OutDim : 0),
                                  Params params = {})
      : shape_(std::move(shape)),
        outDim_(outDim, "GaussianSoftmaxNetwork output dimension"),
        params_(params) {
    ProblemList problems("GaussianSoftmaxNetwork::Params");
    if (params_.maxUnits <= 0) problems.add("maxUnits must be > 0, got ", params_.maxUnits);
    if (params_.initialCapacity < 0)
      problems.add("initialCapacity must be >= 0, got ", params_.initialCapacity);
    problems.throwIfAny();
    reallocate(std::min(params_.initialCapacity, params_.maxUnits));
  }

  // ------------------------------------------------------------ dimensions
  [[nodiscard]] Index stateDim() const noexcept { return shape_.dim(); }
  [[nodiscard]] Index outDim() const noexcept { return outDim_.value(); }
  [[nodiscard]] Index units() const noexcept { return units_; }
  [[nodiscard]] bool empty() const noexcept { return units_ == 0; }
  [[nodiscard]] Index capacity() const noexcept { return centres_.cols(); }
  [[nodiscard]] const Shape& shape() const noexcept { return shape_; }
  [[nodiscard]] const Params& params() const noexcept { return params_; }

  /// Allocations refused because the network was at maxUnits.
  [[nodiscard]] std::uint64_t refusedAllocations() const noexcept { return refused_; }
  /// Incremented by every change of the unit set; a Workspace evaluated at
  /// an older generation is stale.
  [[nodiscard]] std::uint64_t generation() const noexcept { return generation_; }

  // ------------------------------------------------------------ unit table
  /// Centre c_i of unit i, in state units.
  [[nodiscard]] auto centre(Index i) const { return centres_.col(checked(i)); }
  /// Output weights of unit i (row i of W).
  [[nodiscard]] auto weights(Index i) const { return weights_.row(checked(i)); }
  [[nodiscard]] auto weights(Index i) { return weights_.row(checked(i)); }
  /// W restricted to the N live units (N x OutDim).
  [[nodiscard]] auto weightMatrix() const { return weights_.topRows(units_); }
  [[nodiscard]] auto weightMatrix() { return weights_.topRows(units_); }
  /// Eligibility traces e_i, one per unit and output (N x OutDim).
  [[nodiscard]] auto eligibility() const { return eligibility_.topRows(units_); }
  [[nodiscard]] auto eligibility() { return eligibility_.topRows(units_); }
  /// Activation traces xi_i (paper eq. 13), one per unit.
  [[nodiscard]] auto activationTrace() const { return activationTrace_.head(units_); }
  [[nodiscard]] auto activationTrace() { return activationTrace_.head(units_); }
  /// Unit ages psi_i in control steps since allocation (paper §3.2).
  [[nodiscard]] auto unitAgeSteps() const { return ageSteps_.head(units_); }
  [[nodiscard]] auto unitAgeSteps() { return ageSteps_.head(units_); }
  /// A unique id per unit (stable across removal of other units).
  [[nodiscard]] std::uint64_t unitId(Index i) const { return ids_(checked(i)); }
  /// The id the next allocated unit will get.
  [[nodiscard]] std::uint64_t nextUnitId() const noexcept { return nextId_; }

  /// Adds a unit with centre c and zero weights, traces and age.
  /// @param c the centre, StateDim entries, finite.
  /// @return its index, or nullopt (counted) when the network is at maxUnits.
  template <class Derived>
  std::optional<Index> addUnit(const Eigen::MatrixBase<Derived>& c) {
    checkState(c, "GaussianSoftmaxNetwork::addUnit");
    if (units_ >= params_.maxUnits) {
      ++refused_;
      return std::nullopt;
    }
    if (units_ == capacity())
      reallocate(std::min(std::max<Index>(2 * capacity(), 8), params_.maxUnits));
    const Index i = units_++;
    centres_.col(i) = c.template cast<Scalar>();
    StateVector scaled(stateDim());
    shape_.apply(centres_.col(i), scaled);
    scaledCentres_.row(i) = scaled.transpose();
    weights_.row(i).setZero();
    eligibility_.row(i).setZero();
    activationTrace_(i) = Scalar(0);
    ageSteps_(i) = 0;
    ids_(i) = nextId_++;
    ++generation_;
    return i;
  }

  /// Removes unit i with everything it owns; the last unit takes index i.
  void removeUnit(Index i) {
    checked(i);
    const Index last = units_ - 1;
    if (i != last) {
      centres_.col(i) = centres_.col(last);
      scaledCentres_.row(i) = scaledCentres_.row(last);
      weights_.row(i) = weights_.row(last);
      eligibility_.row(i) = eligibility_.row(last);
      activationTrace_(i) = activationTrace_(last);
      ageSteps_(i) = ageSteps_(last);
      ids_(i) = ids_(last);
    }
    --units_;
    ++generation_;
  }

  /// Removes every unit (capacity is kept).
  void clear() noexcept {
    units_ = 0;
    ++generation_;
  }

  /// Restores the id counter and refusal count (checkpoint loading).
  void restoreCounters(std::uint64_t nextUnitId, std::uint64_t refused) {
    for (Index i = 0; i < units_; ++i)
      if (ids_(i) >= nextUnitId)
        throwInvalidArgument("GaussianSoftmaxNetwork::restoreCounters", "next unit id ", nextUnitId,
                             " is not above existing id ", ids_(i));
    nextId_ = nextUnitId;
    refused_ = refused;
  }

  /// Replaces the id of unit i (checkpoint loading; ids must stay unique).
  void setUnitId(Index i, std::uint64_t id) { ids_(checked(i)) = id; }

  // ------------------------------------------------------------ evaluation
  [[nodiscard]] Workspace makeWorkspace() const {
    return Workspace(stateDim(), outDim(), capacity());
  }

  /// Evaluates a, b and y at state s into ws (one evaluation serves the
  /// output, the learning updates and the growth policy).
  /// @param s the state, StateDim entries; must be finite (throws otherwise).
  template <class Derived>
  void evaluate(const Eigen::MatrixBase<Derived>& s, Workspace& ws) const {
    checkState(s, "GaussianSoftmaxNetwork::evaluate");
    ws.reserve(units_);
    ws.units_ = units_;
    ws.generation_ = generation_;
    if (units_ == 0) {
      ws.maxLogActivation_ = -std::numeric_limits<Scalar>::infinity();
      ws.nearest_ = -1;
      ws.output_.setZero();
      return;
    }
    shape_.apply(s.template cast<Scalar>(), ws.scaledState_);
    const auto [shift, nearest] = logActivations(ws.scaledState_, ws.logActivation_);
    const Scalar* logA = ws.logActivation_.data();
    // e_i = exp(log a_i - shift) <= 1, the nearest unit's exactly 1, so the
    // sum is >= 1; a_i = e_i exp(shift) and b_i = e_i / sum.
    auto e = ws.basis_.head(units_);
    Scalar sum;
    if (std::isfinite(shift)) {
      sum = detail::shiftedExpSum(logA, shift, e.data(), units_);
    } else {  // M s overflowed: no meaningful shift; NaN propagates as in eq. 9
      e.array() = (ws.logActivation_.head(units_).array() - shift).exp();
      sum = e.sum();
    }
    ws.activation_.head(units_) = e * detail::expNonPositive(shift);
    e *= Scalar(1) / sum;
    ws.maxLogActivation_ = shift;
    ws.nearest_ = nearest;
    ws.output_.noalias() = weights_.topRows(units_).transpose() * e;
  }

  /// Recomputes ws.output() = W^T b after the weights changed (the basis in
  /// ws is reused; the unit set must not have changed since evaluation).
  void recomputeOutput(Workspace& ws) const {
    AEGSBFN_ASSERT(ws.generation_ == generation_, "workspace is stale: units changed");
    if (units_ == 0) {
      ws.output_.setZero();
      return;
    }
    ws.output_.noalias() = weights_.topRows(units_).transpose() * ws.basis_.head(units_);
  }

  /// Convenience: y(s) with a temporary workspace (allocates; not for loops).
  template <class Derived>
  [[nodiscard]] OutputVector operator()(const Eigen::MatrixBase<Derived>& s) const {
    Workspace ws = makeWorkspace();
    evaluate(s, ws);
    return ws.output();
  }

 private:
  Index checked(Index i) const {
    if (i < 0 || i >= units_)
      throwInvalidArgument("GaussianSoftmaxNetwork", "unit index ", i, " out of range [0, ", units_,
                           ")");
    return i;
  }

  template <class Derived>
  void checkState(const Eigen::MatrixBase<Derived>& s, const char* where) const {
    static_assert(Derived::ColsAtCompileTime == 1 || Derived::ColsAtCompileTime == Dynamic,
                  "GaussianSoftmaxNetwork: a state must be a column vector");
    static_assert(Derived::RowsAtCompileTime == Dynamic || StateDim == Dynamic ||
                      Derived::RowsAtCompileTime == StateDim,
                  "GaussianSoftmaxNetwork: the state has the wrong compile-time size");
    if (s.size() != stateDim() || s.cols() != 1)
      throwInvalidArgument(where, "expected a state of ", stateDim(), " entries, got ", s.rows(),
                           "x", s.cols());
    if (!s.allFinite()) {
      Index bad = 0;
      while (std::isfinite(double(s(bad)))) ++bad;
      throwInvalidArgument(where, "expected a finite state, got ", s(bad), " at entry ", bad);
    }
  }

  struct LargestLogActivation {
    Scalar value;  ///< max_i log a_i
    Index unit;    ///< the first i where it is reached
  };

  /// out(i) = log a_i = -1/2 || M s - M c_i ||^2 for i < units_ (> 0), the
  /// squared norm summed over the state dimensions in order (the same
  /// rounding as a naive loop; the factor -1/2 is exact); returns the largest
  /// and where it first occurs. Units are taken in blocks of one cache line
  /// whose partial sums stay in registers while the dimensions are swept; the
  /// remaining units one by one.
  LargestLogActivation logActivations(const StateVector& scaledState, UnitVector& out) const {
    constexpr Index kBlock = 64 / Index(sizeof(Scalar));
    using BlockArray = Eigen::Array<Scalar, kBlock, 1>;
    const Index n = stateDim();
    Scalar best = -std::numeric_limits<Scalar>::infinity();
    Index bestBlock = 0;  // the first block that holds `best`
    Index i = 0;
    for (; i + kBlock <= units_; i += kBlock) {
      BlockArray acc =
          (scaledCentres_.col(0).template segment<kBlock>(i).array() - scaledState(0)).square();
      for (Index k = 1; k < n; ++k)
        acc +=
            (scaledCentres_.col(k).template segment<kBlock>(i).array() - scaledState(k)).square();
      acc *= Scalar(-0.5);
      out.template segment<kBlock>(i) = acc.matrix();
      const Scalar blockBest = acc.maxCoeff();
      bestBlock = blockBest > best ? i : bestBlock;
      best = blockBest > best ? blockBest : best;
    }
    Index nearest = bestBlock;
    if (i > 0)
      while (nearest + 1 < bestBlock + kBlock && out(nearest) != best) ++nearest;
    for (; i < units_; ++i) {
      Scalar acc = Scalar(0);
      for (Index k = 0; k < n; ++k) {
        const Scalar d = scaledCentres_(i, k) - scaledState(k);
        acc += d * d;
      }
      out(i) = Scalar(-0.5) * acc;
      if (out(i) > best) {
        best = out(i);
        nearest = i;
      }
    }
    return {best, nearest};
  }

  void reallocate(Index newCapacity) {
    const Index n = stateDim();
    centres_.conservativeResize(n, newCapacity);
    scaledCentres_.conservativeResize(newCapacity, n);
    weights_.conservativeResize(newCapacity, outDim());
    eligibility_.conservativeResize(newCapacity, outDim());
    activationTrace_.conservativeResize(newCapacity);
    ageSteps_.conservativeResize(newCapacity);
    ids_.conservativeResize(newCapacity);
  }

  Shape shape_;
  Dimension<OutDim> outDim_;
  Params params_;
  CentreMatrix centres_;
  /// M c_i, one row per unit slot, so evaluate() needs only M s; stored unit-major
  /// per state dimension so that the distance kernel vectorizes across units.
  Eigen::Matrix<Scalar, Eigen::Dynamic, StateDim> scaledCentres_;
  WeightMatrix weights_;
  WeightMatrix eligibility_;
  UnitVector activationTrace_;
  Eigen::Matrix<std::int64_t, Eigen::Dynamic, 1> ageSteps_;
  Eigen::Matrix<std::uint64_t, Eigen::Dynamic, 1> ids_;
  Index units_ = 0;
  std::uint64_t nextId_ = 0;
  std::uint64_t refused_ = 0;
  std::uint64_t generation_ = 0;
};

}  // namespace aegsbfn
