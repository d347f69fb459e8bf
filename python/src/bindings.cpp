// The compiled part of the Python module `sectio` (_sectio). It is thin on purpose: it
// calls exactly the library functions the command line calls (io::read_model_*,
// app::run_model_definition, app::evaluate_section_*), converts results to numpy arrays and
// translates C++ input errors into sectio.InputError. The Pythonic layer is sectio/__init__.py.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <Eigen/Core>
#include <iostream>
#include <sstream>
#include <streambuf>
#include <string>
#include <vector>

#include "app/run_command.hpp"
#include "app/section_command.hpp"
#include "io/model_reader.hpp"
#include "io/result_writer.hpp"
#include "model/beam_model.hpp"
#include "so3/so3.hpp"
#include "solve/static_solver.hpp"

namespace py = pybind11;
using namespace sectio;

namespace {

using Array = py::array_t<double>;

// (n, 3) array from a list of 3-vectors.
Array rows(const std::vector<Eigen::Vector3d>& v) {
  Array a({static_cast<py::ssize_t>(v.size()), py::ssize_t{3}});
  auto m = a.mutable_unchecked<2>();
  for (std::size_t i = 0; i < v.size(); ++i)
    for (int c = 0; c < 3; ++c) m(i, c) = v[i](c);
  return a;
}

Array rows4(const std::vector<Eigen::Vector4d>& v) {
  Array a({static_cast<py::ssize_t>(v.size()), py::ssize_t{4}});
  auto m = a.mutable_unchecked<2>();
  for (std::size_t i = 0; i < v.size(); ++i)
    for (int c = 0; c < 4; ++c) m(i, c) = v[i](c);
  return a;
}

// (n, 3, 3) array of matrices.
Array mats(const std::vector<Eigen::Matrix3d>& v) {
  Array a({static_cast<py::ssize_t>(v.size()), py::ssize_t{3}, py::ssize_t{3}});
  auto m = a.mutable_unchecked<3>();
  for (std::size_t i = 0; i < v.size(); ++i)
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) m(i, r, c) = v[i](r, c);
  return a;
}

Array vector1(const std::vector<double>& v) {
  Array a(static_cast<py::ssize_t>(v.size()));
  auto m = a.mutable_unchecked<1>();
  for (std::size_t i = 0; i < v.size(); ++i) m(i) = v[i];
  return a;
}

// Raises sectio.InputError (defined in Python, sectio/_errors.py) with structured fields.
[[noreturn]] void raise_input_error(const std::string& what, const std::string& file, int line,
                                    int column, const std::string& key,
                                    const std::string& message) {
  py::object cls = py::module_::import("sectio._errors").attr("InputError");
  py::object err = cls(what, file, line, column, key, message);
  PyErr_SetObject(cls.ptr(), err.ptr());
  throw py::error_already_set();
}

[[noreturn]] void raise_model_error(const std::string& what) {
  py::object cls = py::module_::import("sectio._errors").attr("ModelError");
  PyErr_SetObject(cls.ptr(), cls(what).ptr());
  throw py::error_already_set();
}

model::ModelDefinition checked(model::ModelDefinition def) {
  // As `sectio run` does before writing anything: cross-references and stiffness are
  // checked by building the finite element model once.
  try {
    model::BeamModel check(def);
    solve::StaticSolverOptions::from(def.solver).validate();
  } catch (const std::exception& e) {
    raise_model_error(e.what());
  }
  return def;
}

template <typename F>
model::ModelDefinition read_checked(F&& read) {
  model::ModelDefinition def;
  try {
    def = read();
  } catch (const io::InputError& e) {
    raise_input_error(e.what(), e.where().file, e.where().line, e.where().column, e.key_path(),
                      e.message());
  }
  return checked(std::move(def));
}

template <typename F>
std::string section_json(F&& evaluate) {
  try {
    return evaluate().dump();
  } catch (const app::SectionInputError& e) {
    raise_input_error(e.what(), e.file(), e.line() < 0 ? 0 : e.line(), 0, e.key(), e.message());
  }
}

// Copies everything into two buffers: the captured log and (unless quiet) std::cout.
class TeeBuffer : public std::streambuf {
 public:
  TeeBuffer(std::streambuf* a, std::streambuf* b) : a_(a), b_(b) {}

 protected:
  int overflow(int c) override {
    if (c == traits_type::eof()) return traits_type::not_eof(c);
    if (a_) a_->sputc(static_cast<char>(c));
    if (b_) b_->sputc(static_cast<char>(c));
    return c;
  }
  std::streamsize xsputn(const char* s, std::streamsize n) override {
    if (a_) a_->sputn(s, n);
    if (b_) b_->sputn(s, n);
    return n;
  }
  int sync() override { return b_ ? b_->pubsync() : 0; }

 private:
  std::streambuf *a_, *b_;
};

struct PyOutcome {
  app::RunOutcome o;
  std::string log;
};

// The nodal part of a beam's state: positions, displacements, triads, rotations.
py::dict node_dict(const model::BeamSnapshot& b) {
  py::dict d;
  d["name"] = b.name;
  std::vector<Eigen::Vector3d> X(b.x.size()), u(b.x.size()), psi;
  std::vector<Eigen::Vector4d> q;
  for (std::size_t i = 0; i < b.x.size(); ++i) {
    X[i] = i < b.X.size() ? b.X[i] : b.x[i];
    u[i] = b.x[i] - X[i];
  }
  for (const Eigen::Matrix3d& R : b.R) {
    // the same conversions as result.json (io/result_writer.cpp): |psi| <= pi, [w, x, y, z]
    psi.push_back(so3::log(R));
    q.push_back(so3::quaternion_from_matrix(R));
  }
  d["reference_positions"] = rows(X);
  d["positions"] = rows(b.x);
  d["displacements"] = rows(u);
  d["triads"] = mats(b.R);
  d["rotation_vectors"] = rows(psi);
  d["quaternions"] = rows4(q);
  return d;
}

py::dict beam_dict(const model::BeamSnapshot& b) {
  py::dict d = node_dict(b);
  std::vector<Eigen::Vector3d> gx, F, M, f, m, G, O;
  std::vector<double> xi, w;
  std::vector<Eigen::Matrix3d> gtriad;
  for (const auto& g : b.gauss) {
    gx.push_back(g.position);
    F.push_back(g.F);
    M.push_back(g.M);
    f.push_back(g.f);
    m.push_back(g.m);
    G.push_back(g.Gamma);
    O.push_back(g.Omega);
    xi.push_back(g.xi);
    w.push_back(g.weight);
    gtriad.push_back(g.triad);
  }
  d["elements"] = b.elements;
  d["gauss_element"] = py::array_t<int>(static_cast<py::ssize_t>(b.gauss_element.size()),
                                        b.gauss_element.data());
  d["gauss_xi"] = vector1(xi);
  d["gauss_weights"] = vector1(w);
  d["gauss_positions"] = rows(gx);
  d["gauss_triads"] = mats(gtriad);
  d["gauss_forces"] = rows(F);
  d["gauss_moments"] = rows(M);
  d["gauss_spatial_forces"] = rows(f);
  d["gauss_spatial_moments"] = rows(m);
  d["gauss_Gamma"] = rows(G);
  d["gauss_Omega"] = rows(O);
  d["curve"] = rows(b.curve);
  d["curve_triads"] = mats(b.curve_triads);
  return d;
}

py::dict reaction_dict(const model::Reaction& r) {
  py::dict d;
  d["beam"] = r.beam;
  d["node"] = r.node;
  d["force"] = rows({r.force}).attr("reshape")(3);
  d["moment"] = rows({r.moment}).attr("reshape")(3);
  return d;
}

Array vector6(const Eigen::Matrix<double, 6, 1>& v) {
  return vector1(std::vector<double>(v.data(), v.data() + 6));
}

// The keys of a coupling shared by the final record and the step summary.
template <typename C>
py::dict coupling_dict(const C& c) {
  py::dict d;
  d["name"] = c.name;
  d["force"] = rows({c.force}).attr("reshape")(3);
  d["moment"] = rows({c.moment}).attr("reshape")(3);
  d["gap"] = vector6(c.gap);
  d["position_a"] = rows({c.position_a}).attr("reshape")(3);
  d["position_b"] = rows({c.position_b}).attr("reshape")(3);
  d["energy"] = c.energy;
  return d;
}

py::dict interaction_step_dict(const model::InteractionStep& i) {
  py::dict d;
  d["name"] = i.name;
  d["energy"] = i.energy;
  d["element_pairs"] = i.element_pairs;
  d["section_pairs"] = i.section_pairs;
  return d;
}

py::dict interaction_dict(const model::InteractionRecord& r) {
  py::dict d = interaction_step_dict(model::step_summary(r));
  d["points"] = rows(r.points);
  d["forces"] = rows(r.forces);
  d["moments"] = rows(r.moments);
  d["energy_densities"] = vector1(r.energies);
  d["beams"] = r.beams;
  return d;
}

py::dict coupling_record_dict(const model::CouplingRecord& c) {
  py::dict d = coupling_dict(c);
  d["method"] = c.method;
  return d;
}

// A Python list of the dicts `to_dict` makes of `items`.
template <typename V, typename F>
py::list list_of(const V& items, F to_dict) {
  py::list l;
  for (const auto& x : items) l.append(to_dict(x));
  return l;
}

}  // namespace

PYBIND11_MODULE(_sectio, m) {
  m.doc() = "Compiled core of the sectio package (use the `sectio` package, not this module).";

  py::class_<model::ModelDefinition>(m, "ModelDefinition",
                                     "A validated model (model::ModelDefinition).")
      .def_property_readonly("title", [](const model::ModelDefinition& d) { return d.title; })
      .def_property_readonly("beam_names", [](const model::ModelDefinition& d) {
        std::vector<std::string> n;
        for (const auto& b : d.beams) n.push_back(b.name);
        return n;
      });

  m.def("read_model_file",
        [](const std::string& path) { return read_checked([&] { return io::read_model_file(path); }); },
        py::arg("path"), "Reads and validates a model file (io::read_model_file).");
  m.def("read_model_string",
        [](const std::string& text, const std::string& name) {
          return read_checked([&] { return io::read_model_string(text, name); });
        },
        py::arg("text"), py::arg("name"),
        "Reads and validates model text (io::read_model_string); `name` stands for the file.");

  py::class_<PyOutcome>(m, "RunOutcome")
      .def_property_readonly("status_code", [](const PyOutcome& p) { return p.o.status; })
      .def_property_readonly("error", [](const PyOutcome& p) { return p.o.error; })
      .def_property_readonly("status", [](const PyOutcome& p) { return p.o.result.status; })
      .def_property_readonly("message", [](const PyOutcome& p) { return p.o.result.message; })
      .def_property_readonly("title", [](const PyOutcome& p) { return p.o.result.title; })
      .def_property_readonly("load_factor", [](const PyOutcome& p) { return p.o.load_factor; })
      .def_property_readonly("pvd_path", [](const PyOutcome& p) { return p.o.pvd_path; })
      .def_property_readonly("log", [](const PyOutcome& p) { return p.log; })
      .def_property_readonly("steps",
                             [](const PyOutcome& p) {
                               py::list l;
                               for (const auto& s : p.o.result.steps) {
                                 py::dict d;
                                 d["step"] = s.step;
                                 d["load_factor"] = s.load_factor;
                                 d["iterations"] = s.iterations;
                                 d["residual_norms"] = vector1(s.residual_norms);
                                 d["increment_norms"] = vector1(s.increment_norms);
                                 d["energy"] = s.energy;
                                 d["seconds"] = s.seconds;
                                 d["reactions"] = list_of(s.reactions, reaction_dict);
                                 d["interactions"] = list_of(s.interactions, interaction_step_dict);
                                 d["couplings"] =
                                     list_of(s.couplings, coupling_dict<model::CouplingStep>);
                                 l.append(d);
                               }
                               return l;
                             })
      .def_property_readonly(
          "beams", [](const PyOutcome& p) { return list_of(p.o.result.final_state, beam_dict); })
      .def_property_readonly(
          "reactions",
          [](const PyOutcome& p) { return list_of(p.o.result.reactions, reaction_dict); })
      .def_property_readonly(
          "interactions",
          [](const PyOutcome& p) { return list_of(p.o.result.interactions, interaction_dict); })
      .def_property_readonly(
          "couplings",
          [](const PyOutcome& p) { return list_of(p.o.result.couplings, coupling_record_dict); })
      .def_property_readonly("states",
                             [](const PyOutcome& p) {
                               py::list l;
                               for (const app::StepState& s : p.o.states) {
                                 py::dict d;
                                 d["step"] = s.step;
                                 d["beams"] = list_of(s.beams, node_dict);
                                 l.append(d);
                               }
                               return l;
                             })
      .def("to_json", [](const PyOutcome& p) { return io::result_to_json(p.o.result).dump(); },
           "result.json's document as JSON text.");

  m.def("run",
        [](const model::ModelDefinition& def, const std::string& out_dir, bool quiet,
           const std::string& model_text, const std::string& model_file, bool restart,
           bool keep_states) {
          auto p = std::make_unique<PyOutcome>();
          // As `sectio run`: the output folder claimed (locked, inputs never replaced) and
          // the model's fingerprint in every restart block, so --restart can continue it.
          app::RunControl control;
          control.restart = restart;
          control.keep_states = keep_states;
          control.model_hash = app::model_fingerprint(model_text, def);
          app::OutputClaim claim;
          if (!out_dir.empty()) {
            claim = app::claim_output_folder(def, model_file, out_dir, "python sectio.Model.run");
            if (claim.status != app::kConverged) {
              p->o.status = claim.status;
              p->o.error = claim.error;
              return p;
            }
          }
          {
            // The solve runs without the GIL; its log goes to a buffer (and to the process's
            // stdout unless quiet), never through Python objects.
            py::gil_scoped_release release;
            std::ostringstream captured;
            TeeBuffer tee(captured.rdbuf(), quiet ? nullptr : std::cout.rdbuf());
            std::ostream log(&tee);
            p->o = app::run_model_definition(def, out_dir, log, quiet ? nullptr : &std::cout,
                                             control);
            log.flush();
            std::cout.flush();
            p->log = captured.str();
          }
          return p;
        },
        py::arg("definition"), py::arg("out_dir") = "", py::arg("quiet") = true,
        py::arg("model_text") = "", py::arg("model_file") = "", py::arg("restart") = false,
        py::arg("keep_states") = false,
        "Runs app::run_model_definition; writes result.json and VTU into out_dir if given "
        "(claimed as `sectio run` claims it), continues from its restart point if restart, "
        "keeps the nodal state of every converged step (RunOutcome.states) if keep_states.");

  m.def("evaluate_section_file",
        [](const std::string& path, bool hessian, const std::string& table) {
          return section_json([&] { return app::evaluate_section_file(path, hessian, table); });
        },
        py::arg("path"), py::arg("hessian") = false, py::arg("table") = "",
        "JSON text of `sectio section PATH` (app::evaluate_section_file).");
  m.def("evaluate_section_text",
        [](const std::string& text, const std::string& name, bool hessian,
           const std::string& table) {
          return section_json(
              [&] { return app::evaluate_section_text(text, name, hessian, table); });
        },
        py::arg("text"), py::arg("name"), py::arg("hessian") = false, py::arg("table") = "",
        "Same for text in memory; `name` stands for the file.");
}
