#include "kanedyn/kane/compile_system.hpp"

#include <algorithm>
#include <cstdint>
#include <optional>

namespace kanedyn::kane {

std::vector<GiNaC::symbol> tape_inputs(const model::Description& d) {
  std::vector<GiNaC::symbol> in(d.coordinates.begin(), d.coordinates.end());
  in.push_back(d.time);
  in.insert(in.end(), d.parameters.begin(), d.parameters.end());
  return in;
}

namespace {
// Columns [first, last) outside which every partial of the field is structurally zero.
std::pair<std::size_t, std::size_t> speed_support(const std::vector<Vec3>& partial) {
  std::size_t first = partial.size(), last = 0;
  for (std::size_t r = 0; r < partial.size(); ++r)
    if (!partial[r][0].is_zero() || !partial[r][1].is_zero() || !partial[r][2].is_zero()) {
      first = std::min(first, r);
      last = r + 1;
    }
  if (first > last) first = last = 0;
  return {first, last};
}
// Whether the model is a tree of hinges (System's MassMatrixMethod::composite_inertia): q' = u,
// every coordinate the angle of at most one frame's axis-angle rotation and in no other rotation
// or position, and every mass point moved rigidly by each speed: along its chain of `from`
// points, the ones placed in frames that speed turns form an unbroken tail, which starts at the
// same pivot point for every mass point. Returns the structure (with `axis`, `pivot` and `p` still
// to be placed in the tape), or nothing when any condition fails and Q is assembled by points.
struct TreeSpeed {
  std::size_t frame = 0;
  std::optional<std::size_t> pivot;  // point index; none: N's origin
};
struct Tree {
  CompositeLayout layout;
  std::vector<TreeSpeed> speeds;
};

// q' = u: W the identity and X zero.
bool rates_are_speeds(const Derivation& der) {
  if (der.nq != der.nu) return false;
  for (std::size_t j = 0; j < der.nq; ++j) {
    if (!der.X[j].is_zero()) return false;
    for (std::size_t r = 0; r < der.nu; ++r)
      if (!(der.W[j][r] - (j == r ? 1 : 0)).is_zero()) return false;
  }
  return true;
}

// The connected groups of rows (coordinates) and columns (speeds) of W linked by entries that are
// not numbers, kept when square: a body's rotation sequence with its three motion variables, not
// the u = q' rows of its position.
std::vector<KinematicalBlock> kinematical_blocks(const Derivation& der) {
  const std::size_t nq = der.nq, nu = der.nu;
  std::vector<std::size_t> root(nq + nu);  // union-find over rows 0..nq-1 and columns nq..
  for (std::size_t i = 0; i < root.size(); ++i) root[i] = i;
  auto find = [&](std::size_t i) {
    while (root[i] != i) i = root[i] = root[root[i]];
    return i;
  };
  std::vector<bool> varying(nq + nu, false);
  for (std::size_t j = 0; j < nq; ++j)
    for (std::size_t r = 0; r < nu; ++r)
      if (!GiNaC::is_a<GiNaC::numeric>(der.W[j][r])) {
        root[find(j)] = find(nq + r);
        varying[j] = varying[nq + r] = true;
      }
  std::vector<KinematicalBlock> blocks;
  std::vector<std::size_t> block_of(nq + nu, SIZE_MAX);
  for (std::size_t i = 0; i < nq + nu; ++i) {
    if (!varying[i]) continue;
    std::size_t& b = block_of[find(i)];
    if (b == SIZE_MAX) b = blocks.size(), blocks.emplace_back();
    (i < nq ? blocks[b].coordinates : blocks[b].speeds).push_back(i < nq ? i : i - nq);
  }
  std::erase_if(blocks, [](const KinematicalBlock& b) { return b.coordinates.size() != b.speeds.size(); });
  return blocks;
}

bool has_coordinate(const model::Description& d, const GiNaC::ex& e) {
  for (const auto& q : d.coordinates)
    if (e.has(q)) return true;
  return false;
}

// The frames' tree and the frame each coordinate turns (as the angle of its axis-angle rotation).
struct FrameTree {
  std::vector<std::optional<std::size_t>> frame_of;     // per coordinate
  std::vector<std::size_t> parent, depth;               // per frame
  bool within(std::size_t f, std::size_t root) const {  // f in the subtree of root
    while (depth[f] > depth[root]) f = parent[f];
    return f == root;
  }
};

// Nothing when a coordinate appears in a rotation other than as one frame's axis-angle angle.
std::optional<FrameTree> frame_tree(const model::Description& d) {
  const std::size_t nf = d.frames.size();
  FrameTree t;
  t.frame_of.resize(d.coordinates.size());
  t.parent.assign(nf, 0);
  t.depth.assign(nf, 0);
  for (std::size_t f = 1; f < nf; ++f) {
    const model::Rotation& rot = d.frames[f].rotation;
    t.parent[f] = static_cast<std::size_t>(d.frame_index(d.frames[f].parent));
    t.depth[f] = t.depth[t.parent[f]] + 1;
    bool depends = false;
    for (const auto& e : rot.angles) depends = depends || has_coordinate(d, e.value);
    for (const auto& e : rot.quaternion) depends = depends || has_coordinate(d, e.value);
    if (rot.type != model::Rotation::Type::axis_angle) {
      if (depends) return std::nullopt;
      continue;
    }
    if (!has_coordinate(d, rot.angle.value)) continue;
    std::optional<std::size_t> j;
    for (std::size_t k = 0; k < d.coordinates.size(); ++k)
      if (rot.angle.value.is_equal(d.coordinates[k])) j = k;
    if (!j || t.frame_of[*j]) return std::nullopt;
    t.frame_of[*j] = f;
  }
  return t;
}

// No point slides: no disc contact, no coordinate in a position.
bool points_rigid(const model::Description& d) {
  for (const auto& pt : d.points) {
    if (pt.disc_contact) return false;
    for (const auto& c : pt.position.components)
      if (has_coordinate(d, c.value)) return false;
  }
  return true;
}

// Per point: the frame its position is given in and whether that position is zero; the mass
// points: particles, then bodies' mass centers (the members' order).
struct PointFacts {
  std::vector<std::size_t> frame;
  std::vector<bool> zero_position;
  std::vector<std::size_t> mass_point;
  std::size_t n_particles = 0;
};

PointFacts point_facts(const model::Description& d) {
  const std::size_t np = d.points.size();
  PointFacts pf;
  pf.frame.assign(np, 0);
  pf.zero_position.assign(np, false);
  for (std::size_t k = 0; k < np; ++k) {
    const auto& pos = d.points[k].position;
    pf.frame[k] = pos.frame.empty() ? 0 : static_cast<std::size_t>(d.frame_index(pos.frame));
    pf.zero_position[k] =
        pos.components[0].value.is_zero() && pos.components[1].value.is_zero() && pos.components[2].value.is_zero();
  }
  for (const auto& p : d.particles) pf.mass_point.push_back(static_cast<std::size_t>(d.point_index(p.point)));
  for (const auto& b : d.bodies) pf.mass_point.push_back(static_cast<std::size_t>(d.point_index(b.mass_center)));
  pf.n_particles = d.particles.size();
  return pf;
}

// The mass points speed r moves (r turns frame F), all rigidly about one pivot, which it sets in
// `speed`. Nothing when a point moves otherwise, when a body's frame turns without its mass
// center (or the reverse), or when the pivots differ.
std::optional<std::vector<bool>> moved_rigidly(const model::Description& d, const FrameTree& ft, const PointFacts& pf,
                                               std::size_t F, TreeSpeed& speed) {
  enum class State { still, turned, broken };
  const std::size_t np = d.points.size(), nm = pf.mass_point.size();
  // Per point, in `from` order: still, turned rigidly about pivot[k], or moved otherwise.
  std::vector<State> state(np, State::still);
  std::vector<std::optional<std::size_t>> pivot(np);
  for (std::size_t k = 0; k < np; ++k) {
    const model::Point& pt = d.points[k];
    const std::optional<std::size_t> from =
        pt.from.empty() ? std::nullopt : std::optional<std::size_t>(static_cast<std::size_t>(d.point_index(pt.from)));
    const State base = from ? state[*from] : State::still;
    if (pf.zero_position[k] || base == State::broken) {
      state[k] = base;
      if (from) pivot[k] = pivot[*from];
    } else if (ft.within(pf.frame[k], F)) {
      state[k] = State::turned;
      pivot[k] = base == State::turned ? pivot[*from] : from;
    } else {
      state[k] = base == State::turned ? State::broken : State::still;
    }
  }
  std::vector<bool> moves(nm, false);
  std::optional<std::optional<std::size_t>> common;
  for (std::size_t i = 0; i < nm; ++i) {
    const std::size_t k = pf.mass_point[i];
    if (state[k] == State::broken) return std::nullopt;
    // A body turns with its frame: the frame must be turned exactly when its mass center is.
    const bool is_body = i >= pf.n_particles;
    const bool body_turns =
        is_body && ft.within(static_cast<std::size_t>(d.frame_index(d.bodies[i - pf.n_particles].frame)), F);
    if (is_body && body_turns != (state[k] == State::turned)) return std::nullopt;
    if (state[k] != State::turned) continue;
    if (common && *common != pivot[k]) return std::nullopt;
    common = pivot[k];
    moves[i] = true;
  }
  if (common) speed.pivot = *common;
  return moves;
}

// Parents: the speed of the nearest enclosing turned frame that moves some mass; `order` the
// speeds that move mass.
void link_parents(const FrameTree& ft, const std::vector<std::vector<bool>>& moves, CompositeLayout& cl) {
  const std::size_t nu = moves.size();
  cl.speeds.resize(nu);
  std::vector<std::optional<std::size_t>> speed_of_frame(ft.parent.size());
  for (std::size_t r = 0; r < nu; ++r)
    if (ft.frame_of[r]) speed_of_frame[*ft.frame_of[r]] = r;
  auto any_mass = [&](std::size_t r) { return std::find(moves[r].begin(), moves[r].end(), true) != moves[r].end(); };
  for (std::size_t r = 0; r < nu; ++r) {
    if (!ft.frame_of[r] || !any_mass(r)) continue;
    cl.order.push_back(r);
    cl.speeds[r].parent = r;
    for (std::size_t f = *ft.frame_of[r]; f != 0;) {
      f = ft.parent[f];
      if (speed_of_frame[f] && any_mass(*speed_of_frame[f])) {
        cl.speeds[r].parent = *speed_of_frame[f];
        break;
      }
    }
  }
}

// The sets of moved mass points nest along parents and are disjoint otherwise.
bool sets_nest(const std::vector<std::vector<bool>>& moves, const CompositeLayout& cl) {
  auto ancestor = [&](std::size_t a, std::size_t r) {  // a's set encloses r's along parents
    for (;; r = cl.speeds[r].parent) {
      if (r == a) return true;
      if (cl.speeds[r].parent == r) return false;
    }
  };
  const std::size_t nm = moves.empty() ? 0 : moves[0].size();
  for (std::size_t a : cl.order)
    for (std::size_t b : cl.order) {
      if (a == b) continue;
      const bool encloses = ancestor(a, b);
      for (std::size_t i = 0; i < nm; ++i)
        if (moves[b][i] && !moves[a][i] && encloses) return false;
        else if (moves[b][i] && moves[a][i] && !encloses && !ancestor(b, a)) return false;
    }
  return true;
}

// Parents before children; each moved mass point a member of its innermost set.
void place_members(const FrameTree& ft, const PointFacts& pf, const std::vector<std::vector<bool>>& moves,
                   CompositeLayout& cl) {
  const auto depth_of = [&](std::size_t r) { return ft.depth[*ft.frame_of[r]]; };
  std::stable_sort(cl.order.begin(), cl.order.end(),
                   [&](std::size_t a, std::size_t b) { return depth_of(a) < depth_of(b); });
  for (std::size_t i = 0; i < pf.mass_point.size(); ++i) {
    std::optional<std::size_t> inner;
    for (std::size_t r : cl.order)
      if (moves[r][i] && (!inner || depth_of(r) > depth_of(*inner))) inner = r;
    if (!inner) continue;
    CompositeMember mb;
    mb.body = i >= pf.n_particles;
    mb.index = mb.body ? i - pf.n_particles : i;
    mb.speed = *inner;
    cl.members.push_back(mb);
  }
}

std::optional<Tree> hinge_tree(const model::Description& d, const Derivation& der) {
  if (!rates_are_speeds(der)) return std::nullopt;
  const std::optional<FrameTree> ft = frame_tree(d);
  if (!ft || !points_rigid(d)) return std::nullopt;
  const PointFacts pf = point_facts(d);
  Tree tree;
  tree.speeds.resize(der.nu);
  std::vector<std::vector<bool>> moves(der.nu, std::vector<bool>(pf.mass_point.size(), false));
  for (std::size_t r = 0; r < der.nu; ++r) {
    if (!ft->frame_of[r]) continue;  // moves nothing: q_r is in no rotation or position
    tree.speeds[r].frame = *ft->frame_of[r];
    std::optional<std::vector<bool>> moved = moved_rigidly(d, *ft, pf, *ft->frame_of[r], tree.speeds[r]);
    if (!moved) return std::nullopt;
    moves[r] = std::move(*moved);
  }
  link_parents(*ft, moves, tree.layout);
  if (!sets_nest(moves, tree.layout)) return std::nullopt;
  place_members(*ft, pf, moves, tree.layout);
  return tree;
}

}  // namespace

struct SystemCompiler {
  static CompiledSystem run(std::shared_ptr<const model::Description> description, const Derivation& der);
};

CompiledSystem compile_system(std::shared_ptr<const model::Description> description, const Derivation& derivation) {
  return SystemCompiler::run(std::move(description), derivation);
}

CompiledSystem SystemCompiler::run(std::shared_ptr<const model::Description> description, const Derivation& der) {
  CompiledSystem out;
  System& sys = out.system;
  sys.description_ = description;
  const model::Description& d = *description;
  sys.default_parameters_ = d.parameter_values;
  sys.nq_ = der.nq;
  sys.nu_ = der.nu;
  sys.num_holonomic_ = der.holonomic.size();
  sys.num_constraints_ = der.C.size();

  for (const auto& name : d.constraints.dependent)
    sys.partition_.dependent.push_back(static_cast<std::size_t>(d.speed_index(name)));
  sys.partition_.independent = independent_speeds(sys.partition_.dependent, sys.nu_);
  sys.partition_.row_names = der.constraint_names;
  for (std::size_t f = 0; f < d.frames.size(); ++f) {
    const model::Rotation& r = d.frames[f].rotation;
    if (d.frames[f].parent.empty() || r.type != model::Rotation::Type::quaternion) continue;
    QuaternionLayout ql{f, {}};
    bool coordinates = true;
    for (std::size_t i = 0; i < 4 && coordinates; ++i) {
      const int j = GiNaC::is_a<GiNaC::symbol>(r.quaternion[i].value)
                        ? d.coordinate_index(GiNaC::ex_to<GiNaC::symbol>(r.quaternion[i].value).get_name())
                        : -1;
      coordinates = j >= 0 && GiNaC::ex(d.coordinates[static_cast<std::size_t>(j)]).is_equal(r.quaternion[i].value);
      if (coordinates) ql.coordinates[i] = static_cast<std::size_t>(j);
    }
    if (coordinates) sys.quaternions_.push_back(ql);
  }

  sys.kinematical_blocks_ = kinematical_blocks(der);

  for (const auto& f : der.holonomic) out.holonomic.place(f);
  for (std::size_t j = 0; j < sys.nq_; ++j)
    for (std::size_t i = 0; i < sys.num_holonomic_; ++i) out.holonomic.place(der.holonomic_jacobian[i][j]);
  sys.holonomic_tape_ = compile::TapeBuilder::from(tape_inputs(d), &der.graph, out.holonomic);

  auto place = [&](const GiNaC::ex& e) { return out.kinematic.place(e); };
  const auto next_offset = [&] { return out.kinematic.size(); };
  for (std::size_t r = 0; r < sys.nu_; ++r)
    for (std::size_t j = 0; j < sys.nq_; ++j) place(der.W[j][r]);
  for (std::size_t j = 0; j < sys.nq_; ++j) place(der.X[j]);
  for (std::size_t r = 0; r < sys.nu_; ++r)
    for (std::size_t i = 0; i < sys.num_constraints_; ++i) place(der.C[i][r]);
  for (std::size_t i = 0; i < sys.num_constraints_; ++i) place(der.c[i]);
  auto place_field = [&](const LinearInSpeeds& f, std::size_t& partial_at, std::size_t& remainder_at) {
    partial_at = next_offset();
    for (std::size_t r = 0; r < sys.nu_; ++r)
      for (int i = 0; i < 3; ++i) place(f.partial[r][i]);
    remainder_at = next_offset();
    for (int i = 0; i < 3; ++i) place(f.remainder[i]);
  };
  sys.points_.resize(d.points.size());
  for (std::size_t k = 0; k < d.points.size(); ++k) {
    place_field(der.points[k].v_NP_N, sys.points_[k].J, sys.points_[k].v_t);
    std::tie(sys.points_[k].first_speed, sys.points_[k].last_speed) = speed_support(der.points[k].v_NP_N.partial);
  }
  for (const auto& p : d.particles) {
    ParticleLayout pl;
    pl.point = static_cast<std::size_t>(d.point_index(p.point));
    pl.mass = place(p.mass.value);
    sys.particles_.push_back(pl);
  }
  for (std::size_t k = 0; k < d.bodies.size(); ++k) {
    const model::Body& body = d.bodies[k];
    BodyLayout bl;
    bl.point = static_cast<std::size_t>(d.point_index(body.mass_center));
    place_field(der.bodies[k].w_NB_B, bl.Wb, bl.w_t);
    const auto& R = der.frames[d.frame_index(body.frame)].R_NF;
    bl.R_NB = next_offset();
    for (int j = 0; j < 3; ++j)
      for (int i = 0; i < 3; ++i) place(R[3 * i + j]);
    bl.mass = place(body.mass.value);
    bl.inertia = next_offset();
    const auto& I = body.inertia;  // Ixx, Iyy, Izz, Ixy, Iyz, Izx
    const GiNaC::ex M[9] = {I[0].value, I[3].value, I[5].value, I[3].value, I[1].value,
                            I[4].value, I[5].value, I[4].value, I[2].value};
    for (const auto& e : M) place(e);
    std::tie(bl.first_speed, bl.last_speed) = speed_support(der.bodies[k].w_NB_B.partial);
    sys.bodies_.push_back(bl);
  }
  auto vanishes = [](const Vec3& v) { return v[0].is_zero() && v[1].is_zero() && v[2].is_zero(); };
  sys.quadratic_kinetic_energy_ = true;
  for (const auto& p : sys.particles_)
    sys.quadratic_kinetic_energy_ = sys.quadratic_kinetic_energy_ && vanishes(der.points[p.point].v_NP_N.remainder);
  for (std::size_t k = 0; k < d.bodies.size(); ++k)
    sys.quadratic_kinetic_energy_ = sys.quadratic_kinetic_energy_ &&
                                    vanishes(der.points[sys.bodies_[k].point].v_NP_N.remainder) &&
                                    vanishes(der.bodies[k].w_NB_B.remainder);
  if (std::optional<Tree> tree = hinge_tree(d, der)) {
    CompositeLayout& cl = tree->layout;
    // Estimated work (calibrated on the chain's bench_dynamics BM_ChainMassMatrix*): the point
    // sum's triangle entries against the recursion's per-set and per-pair work.
    std::size_t by_points = 0, by_composites = 40 * (cl.order.size() + cl.members.size());
    auto triangle = [](std::size_t n) { return n * (n + 1) / 2; };
    for (const auto& p : sys.particles_)
      by_points += triangle(sys.points_[p.point].last_speed - sys.points_[p.point].first_speed);
    for (const auto& b : sys.bodies_)
      by_points += triangle(sys.points_[b.point].last_speed - sys.points_[b.point].first_speed) +
                   3 * triangle(b.last_speed - b.first_speed);
    for (std::size_t k : cl.order)
      for (std::size_t j = k;; j = cl.speeds[j].parent) {
        by_composites += 4;
        if (cl.speeds[j].parent == j) break;
      }
    if (by_composites < by_points) sys.mass_matrix_method_ = MassMatrixMethod::composite_inertia;
    auto place_vec = [&](const Vec3& v) {
      const std::size_t at = next_offset();
      for (const auto& e : v) place(e);
      return at;
    };
    for (std::size_t r : cl.order) {
      const TreeSpeed& ts = tree->speeds[r];
      cl.speeds[r].axis = place_vec(der.frames[ts.frame].w_NF_N.partial[r]);
      cl.speeds[r].pivot = place_vec(ts.pivot ? der.points[*ts.pivot].p_NoP_N : Vec3{0, 0, 0});
    }
    for (CompositeMember& mb : cl.members) {
      const std::size_t point = mb.body ? sys.bodies_[mb.index].point : sys.particles_[mb.index].point;
      mb.p = place_vec(der.points[point].p_NoP_N);
    }
    sys.composite_ = std::move(cl);
  }
  if (d.state) {
    compile::Outputs state_values;
    for (const auto& e : d.state->expressions) {
      state_values.place(e.value.value);
      const int i = e.speed ? d.speed_index(e.name) : d.coordinate_index(e.name);
      sys.state_targets_.push_back({e.speed, static_cast<std::size_t>(i)});
    }
    sys.state_tape_ = compile::TapeBuilder::from(tape_inputs(d), &der.graph, state_values);
  }
  sys.kinematic_size_ = out.kinematic.size();
  sys.kinematic_tape_ = compile::TapeBuilder::from(tape_inputs(d), &der.graph, out.kinematic);
  return out;
}

}  // namespace kanedyn::kane
