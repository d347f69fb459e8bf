#include "model/section_beam_interaction.hpp"
#include "model/parallel_errors.hpp"

#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>
#include <map>
#include <sstream>

#include "interaction/element_pair.hpp"
#include "interaction/pair_search.hpp"
#include "interaction/section_beam_pair.hpp"
#include "model/beam_model.hpp"
#include "model/interactions.hpp"
#include "potential/section_beam_law.hpp"

namespace sectio::model {

namespace {
using Vec3 = Eigen::Vector3d;
using interaction::LocalSystem;

std::string where_prefix(const InteractionDefinition& d) {
  std::ostringstream s;
  if (!d.where.file.empty()) {
    s << d.where.file;
    if (d.where.line > 0) s << ":" << d.where.line;
    if (d.where.column > 0) s << ":" << d.where.column;
    s << ": ";
  }
  s << "interaction '" << d.name << "': ";
  return s.str();
}
}  // namespace

struct SectionBeamInteraction::Impl {
  InteractionDefinition def;
  const std::vector<ModelElement>* elements = nullptr;
  std::vector<BeamPart> beams;
  std::vector<int> beam_ids;                  // participating beams
  std::vector<int> participants;              // their elements
  std::vector<int> beam_of;                   // per global element
  std::vector<std::vector<interaction::SamplePoint>> rule;  // per global element
  std::vector<double> radius, density;        // per beam (participants)
  // ordered (section beam, partner beam) roles and their weight
  std::vector<std::pair<int, int>> roles;
  double role_weight = 1;
  std::map<std::pair<int, int>, std::shared_ptr<const potential::SectionBeamLaw>> laws;  // by role
  double search = std::numeric_limits<double>::infinity();  // centroid-axis distance bound
};

SectionBeamInteraction::SectionBeamInteraction(const InteractionDefinition& d,
                                               const std::vector<BeamPart>& beams,
                                               const std::vector<ModelElement>& elements,
                                               const std::vector<BeamDefinition>& beam_definitions)
    : impl_(std::make_unique<Impl>()) {
  Impl& im = *impl_;
  im.def = d;
  im.elements = &elements;
  im.beams = beams;
  const std::string where = where_prefix(d);
  auto find = [&](const std::string& name) {
    for (std::size_t b = 0; b < beams.size(); ++b)
      if (beams[b].name == name) return int(b);
    throw ModelError(where + "no beam named '" + name + "'");
  };
  if (d.pairs == InteractionDefinition::Pairs::Within)
    throw ModelError(where + "section_beam interacts two different beams (between), not a beam "
                             "with itself");
  if (d.points < 1 || d.points > 32 || d.segments < 1 || d.segments > 64)
    throw ModelError(where + "points must be in 1..32 and segments in 1..64");
  im.radius.assign(beams.size(), 0.0);
  im.density.assign(beams.size(), 0.0);
  auto set_section = [&](int b, const std::optional<section::Shape>& shape, double rho) {
    const BeamDefinition& bd = beam_definitions[b];
    double R = 0;
    if (shape) {
      if (shape->kind != section::ShapeKind::Circle)
        throw ModelError(where + "section_beam needs circular sections (the partner is "
                                 "integrated in closed form as a circular cylinder): the "
                                 "interaction's section for beam '" + bd.name + "' is not a circle");
      R = shape->radius;
    } else {
      if (bd.section.kind != SectionDefinition::Kind::Circle)
        throw ModelError(where + "section_beam needs circular sections (the partner is "
                                 "integrated in closed form as a circular cylinder): beam '" +
                         bd.name + "' has another section");
      R = bd.section.radius;
    }
    im.radius[b] = R;
    im.density[b] = rho;
  };
  if (d.pairs == InteractionDefinition::Pairs::Between) {
    const int a = find(d.beam_a), b = find(d.beam_b);
    if (a == b) throw ModelError(where + "between needs two different beams");
    im.beam_ids = {a, b};
    set_section(a, d.shape_a, d.density_a);
    set_section(b, d.shape_b, d.density_b);
    im.roles.emplace_back(a, b);
    if (d.section_beam.both_roles) im.roles.emplace_back(b, a);
  } else {
    for (std::size_t b = 0; b < beams.size(); ++b) {
      im.beam_ids.push_back(int(b));
      set_section(int(b), d.shape_a, d.density_a);
    }
    for (int a : im.beam_ids)
      for (int b : im.beam_ids)
        if (a < b || (a > b && d.section_beam.both_roles)) im.roles.emplace_back(a, b);
    std::sort(im.roles.begin(), im.roles.end());
  }
  im.role_weight = d.section_beam.both_roles ? 0.5 : 1.0;
  // one law per distinct (R1, rho1, R2, rho2)
  std::vector<potential::SectionBeamLaw::Term> terms;
  try {
    terms = potential::SectionBeamLaw::power_terms(d.ssip.potential);
  } catch (const std::invalid_argument& e) {
    throw ModelError(where + e.what());
  }
  std::map<std::array<double, 4>, std::shared_ptr<const potential::SectionBeamLaw>> by_key;
  for (const auto& [a, b] : im.roles) {
    const std::array<double, 4> key{im.radius[a], im.density[a], im.radius[b], im.density[b]};
    auto it = by_key.find(key);
    if (it == by_key.end()) {
      try {
        it = by_key
                 .emplace(key, std::make_shared<potential::SectionBeamLaw>(
                                   terms, key[1], key[0], key[3], key[2], d.ssip.regularization))
                 .first;
      } catch (const std::invalid_argument& e) {
        throw ModelError(where + e.what());
      }
    }
    im.laws[{a, b}] = it->second;
  }
  im.beam_of.assign(elements.size(), -1);
  im.rule.resize(elements.size());
  double Rmax = 0;
  for (int b : im.beam_ids) {
    Rmax = std::max(Rmax, im.radius[b]);
    const BeamPart& part = beams[b];
    const std::vector<double> starts = element_starts(part, elements);
    for (int e = 0; e < part.num_elements; ++e) {
      const int ge = part.first_element + e;
      im.participants.push_back(ge);
      im.beam_of[ge] = b;
      im.rule[ge] = interaction::element_rule(elements[ge].element, d.points, d.segments, starts[e]);
    }
  }
  if (d.cutoff > 0) im.search = d.cutoff;
  if (d.section_beam.gap_cutoff > 0)
    im.search = std::min(im.search, d.section_beam.gap_cutoff + 2.0 * Rmax);
}

SectionBeamInteraction::~SectionBeamInteraction() = default;

double SectionBeamInteraction::assemble(const NodalState& state, bool want_tangent,
                                        const std::function<void(const LocalSystem&)>& add,
                                        InteractionRecord* record,
                                        const std::vector<char>* owned) const {
  const Impl& im = *impl_;
  const auto& els = *im.elements;
  const int np = int(im.participants.size());
  std::vector<interaction::ElementView> views(els.size());
  std::vector<std::vector<beam::SectionKinematics>> kin(els.size());
  ParallelErrors errors;
#pragma omp parallel for schedule(static) if (np >= 32)
  for (int k = 0; k < np; ++k) try {
    const int ge = im.participants[k];
    interaction::ElementView& v = views[ge];
    v.element = &els[ge].element;
    for (int n : els[ge].nodes) {
      v.x.push_back(state.x[n]);
      v.R.push_back(state.q[n].toRotationMatrix());
    }
    for (const auto& p : im.rule[ge]) kin[ge].push_back(els[ge].element.section(v.x, v.R, p.xi));
  } catch (...) {
    errors.keep(k);
  }
  errors.rethrow();
  // candidate partner elements per element (pair search on boxes around the centerline
  // points, enlarged by half the search distance)
  std::vector<std::vector<int>> candidates(els.size());
  {
    std::vector<std::pair<int, int>> pairs;
    auto same_beam = [&](int i, int j) {
      return im.beam_of[im.participants[i]] == im.beam_of[im.participants[j]];
    };
    if (std::isfinite(im.search)) {
      std::vector<interaction::Box> boxes(np);
      for (int k = 0; k < np; ++k) {
        const int ge = im.participants[k];
        std::vector<Vec3> pts = views[ge].x;
        for (const auto& s : kin[ge]) pts.push_back(s.position);
        boxes[k] = interaction::bounding_box(pts, 0.5 * im.search);
      }
      pairs = interaction::overlapping_pairs(boxes, same_beam);
    } else {
      for (int i = 0; i < np; ++i)
        for (int j = i + 1; j < np; ++j)
          if (!same_beam(i, j)) pairs.emplace_back(i, j);
    }
    for (const auto& [i, j] : pairs) {
      candidates[im.participants[i]].push_back(im.participants[j]);
      candidates[im.participants[j]].push_back(im.participants[i]);
    }
    for (auto& c : candidates) std::sort(c.begin(), c.end());
  }
  // partner beams of each section beam
  std::vector<std::vector<int>> partners(im.beams.size());
  for (const auto& [a, b] : im.roles) partners[a].push_back(b);

  struct Task {
    int ea;
    std::vector<std::pair<int, LocalSystem>> out;  // by partner element, ascending
    std::vector<interaction::SampleLoad> loads;
    int sections = 0;
    std::exception_ptr error;  // an exception may not leave the parallel region
  };
  std::vector<Task> tasks;
  for (int ge : im.participants)
    if (!partners[im.beam_of[ge]].empty() && !candidates[ge].empty() && (!owned || record || (*owned)[ge]))
      tasks.push_back(Task{ge, {}, {}, 0, nullptr});
  const int nt = int(tasks.size());
  const double search2 = std::isfinite(im.search) ? im.search * im.search : INFINITY;
  const double gap_cut = im.def.section_beam.gap_cutoff > 0 ? im.def.section_beam.gap_cutoff : INFINITY;
#pragma omp parallel for schedule(dynamic, 4) if (nt >= 16)
  for (int t = 0; t < nt; ++t) try {
    Task& task = tasks[t];
    const int ea = task.ea, ba = im.beam_of[ea];
    std::map<int, LocalSystem> systems;
    if (record) task.loads.assign(im.rule[ea].size(), {});
    for (std::size_t p = 0; p < im.rule[ea].size(); ++p) {
      const beam::SectionKinematics& ks = kin[ea][p];
      for (int bb : partners[ba]) {
        // closest point on beam bb among the candidates: an interior projection, or else the
        // nearest element end if it is an interior node of bb (kink), or none (beyond an end)
        int best = -1;
        double best_xi = 0, best_d = INFINITY;
        bool fixed = false;
        for (int eb : candidates[ea]) {
          if (im.beam_of[eb] != bb) continue;
          const interaction::CenterlineProjection pr =
              interaction::project_on_centerline(views[eb], ks.position);
          if (pr.converged && std::abs(pr.xi) <= 1.0 + 1e-12 && pr.distance < best_d) {
            best = eb;
            best_xi = pr.xi;
            best_d = pr.distance;
          }
        }
        if (best < 0) {
          bool at_end = false;
          const BeamPart& part = im.beams[bb];
          for (int eb : candidates[ea]) {
            if (im.beam_of[eb] != bb) continue;
            for (int side = 0; side < 2; ++side) {
              const int node = side ? int(views[eb].x.size()) - 1 : 0;
              const double dist = (ks.position - views[eb].x[node]).norm();
              if (dist < best_d) {
                best_d = dist;
                best = eb;
                best_xi = side ? 1.0 : -1.0;
                at_end = (side == 0 && eb == part.first_element) ||
                         (side == 1 && eb == part.first_element + part.num_elements - 1);
              }
            }
          }
          if (best < 0 || at_end) continue;
          fixed = true;
        }
        if (best_d * best_d > search2) continue;
        const potential::SectionBeamLaw& law = *im.laws.at({ba, bb});
        if (std::isfinite(gap_cut)) {
          std::vector<double> N, dN, d2N, d3N;
          interaction::lagrange_shapes(int(views[best].x.size()), best_xi, N, dN, d2N, d3N);
          Vec3 r = Vec3::Zero(), r1 = Vec3::Zero();
          for (std::size_t k = 0; k < N.size(); ++k) {
            r += N[k] * views[best].x[k];
            r1 += dN[k] * views[best].x[k];
          }
          if (law.gap(ks.position, ks.triad.col(0), r, r1) > gap_cut) continue;
        }
        LocalSystem& o = systems[best];
        ++task.sections;
        interaction::add_section_beam(law, views[ea], ks, views[best], best_xi, fixed,
                                      im.role_weight * im.rule[ea][p].weight, want_tangent, o,
                                      record ? &task.loads[p] : nullptr);
      }
    }
    for (auto& [eb, o] : systems) {
      o.dofs.clear();
      for (int ge : {ea, eb})
        for (int n : els[ge].nodes)
          for (int c = 0; c < 6; ++c) o.dofs.push_back(6 * n + c);
      task.out.emplace_back(eb, std::move(o));
    }
  } catch (...) {
    tasks[t].error = std::current_exception();
  }
  for (const Task& task : tasks)
    if (task.error) std::rethrow_exception(task.error);
  double energy = 0;
  int systems = 0, sections = 0;
  for (const Task& task : tasks) {
    sections += task.sections;
    for (const auto& [eb, o] : task.out) {
      if (!o.residual.allFinite() || !std::isfinite(o.energy) ||
          (want_tangent && !o.tangent.allFinite()))
        throw std::domain_error("non-finite interaction '" + im.def.name + "' between beam '" +
                                im.beams[im.beam_of[task.ea]].name + "' and beam '" +
                                im.beams[im.beam_of[eb]].name +
                                "' (section_beam: sections too close? see g_reg)");
      energy += o.energy;
      ++systems;
      add(o);
    }
  }
  if (record) {
    record->name = im.def.name;
    record->energy = energy;
    record->element_pairs = systems;
    record->section_pairs = sections;
    record->points.clear();
    record->forces.clear();
    record->moments.clear();
    record->energies.clear();
    record->beams.clear();
    std::map<int, const Task*> by_element;
    for (const Task& t : tasks) by_element[t.ea] = &t;
    for (int ge : im.participants) {
      const auto it = by_element.find(ge);
      for (std::size_t p = 0; p < im.rule[ge].size(); ++p) {
        const double w = im.rule[ge][p].weight;
        const interaction::SampleLoad l =
            it == by_element.end() ? interaction::SampleLoad{} : it->second->loads[p];
        record->points.push_back(kin[ge][p].position);
        record->energies.push_back(l.energy / w);
        record->forces.push_back(l.force / w);
        record->moments.push_back(l.moment / w);
        record->beams.push_back(im.beams[im.beam_of[ge]].name);
      }
    }
  }
  return energy;
}

}  // namespace sectio::model
