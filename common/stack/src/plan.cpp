#include "uuv/stack/plan.hpp"

namespace uuv::stack {

bool Reference::merge(const PlanMessage& m) {
  if (m.piece_count < 1) return false;
  const bool later = m.decided_at_ns > decided_at_ns_ ||
                     (m.decided_at_ns == decided_at_ns_ && m.plan_id > plan_id_);
  if (count_ > 0 && !later) return false;
  plan_id_ = m.plan_id;
  decided_at_ns_ = m.decided_at_ns;
  const PlanPiece& fresh = m.newest();
  if (count_ == 0 && m.piece_count == 2) {
    pieces_[0] = m.pieces[0];
    count_ = 1;
  }
  while (count_ > 0 && pieces_[count_ - 1].start_ns >= fresh.start_ns) --count_;
  if (count_ == kCapacity) {
    for (std::size_t i = 1; i < kCapacity; ++i) pieces_[i - 1] = pieces_[i];
    --count_;
  }
  pieces_[count_] = fresh;
  ++count_;
  return true;
}

void Reference::prune(Nanos t_ns) {
  std::size_t first_needed = 0;
  while (first_needed + 1 < count_ && pieces_[first_needed + 1].start_ns <= t_ns) ++first_needed;
  if (first_needed == 0) return;
  for (std::size_t i = first_needed; i < count_; ++i) pieces_[i - first_needed] = pieces_[i];
  count_ -= first_needed;
}

const PlanPiece* Reference::piece_at(Nanos t_ns) const {
  if (count_ == 0) return nullptr;
  std::size_t i = 0;
  while (i + 1 < count_ && pieces_[i + 1].start_ns <= t_ns) ++i;
  return &pieces_[i];
}

core::Setpoint Reference::evaluate(Nanos t_ns, const core::DepthModel& model) const {
  const PlanPiece* p = piece_at(t_ns);
  if (p == nullptr) return {};
  if (t_ns >= p->start_ns) return p->evaluate(t_ns);
  core::Setpoint rest = p->evaluate(p->start_ns);
  rest.velocity_mps = 0.0;
  rest.accel_mps2 = 0.0;
  rest.thrust_n = model.N_n;
  return rest;
}

Nanos Reference::end_ns() const { return count_ == 0 ? 0 : pieces_[count_ - 1].end_ns(); }

}  // namespace uuv::stack
