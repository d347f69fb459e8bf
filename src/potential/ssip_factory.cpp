#include "potential/ssip_factory.hpp"

#include "potential/disk_closed_form_law.hpp"
#include "potential/molecular_law.hpp"
#include "potential/quadratic_law.hpp"
#include "potential/tabulated_law.hpp"

namespace sectio::potential {

namespace {
bool homogeneous_circle(const section::CrossSection& s, bool allow_annulus) {
  using section::ShapeKind;
  return (s.shape.kind == ShapeKind::Circle ||
          (allow_annulus && s.shape.kind == ShapeKind::Annulus)) &&
         s.density.is_uniform();
}
}  // namespace

std::shared_ptr<const SsipLaw> make_ssip_law(const SsipDefinition& def,
                                             const section::CrossSection& s1,
                                             const section::CrossSection& s2) {
  using Kind = SsipDefinition::Kind;
  const MoleculePotential& phi = def.potential;
  switch (def.kind) {
    case Kind::Quadrature:
      return std::make_shared<MolecularLaw>(s1, s2, phi, def.resolution);
    case Kind::Table:
      try {
        return std::make_shared<TabulatedLaw>(TabulatedLaw::load(def.table_file));
      } catch (const std::invalid_argument& e) {
        throw SsipDefinitionError(e.what());
      }
    case Kind::Quadratic:
      try {
        return std::make_shared<QuadraticLaw>(def.C_R, def.C_Psi);
      } catch (const std::invalid_argument& e) {
        throw SsipDefinitionError(e.what());
      }
    case Kind::LargeSeparation:
    case Kind::SmallGap:
      break;
  }
  const std::string name = def.kind == Kind::LargeSeparation ? "large_separation" : "small_gap";
  double k = 0, m = 0;
  if (!phi.single_power(k, m))
    throw SsipDefinitionError(name +
                              " needs a single power law {type: power, k, m} "
                              "(coulomb and steric count) without a sum");
  if (phi.regularization() > 0)
    throw SsipDefinitionError(name + ": x_reg has no meaning for a closed-form law");
  if (def.kind == Kind::LargeSeparation) {
    if (!homogeneous_circle(s1, true) || !homogeneous_circle(s2, true))
      throw SsipDefinitionError(
          "large_separation needs homogeneous circular sections (circle or annulus)");
    return std::make_shared<DiskLargeSeparationLaw>(
        DiskLargeSeparationLaw::from_sections(s1, s2, phi, def.terms));
  }
  if (!homogeneous_circle(s1, false) || !homogeneous_circle(s2, false))
    throw SsipDefinitionError("small_gap needs homogeneous circles (no annulus)");
  if (m != 6) throw SsipDefinitionError("small_gap is the van der Waals law: needs m = 6");
  return std::make_shared<DiskSmallGapVdwLaw>(k, s1.density.value, s1.shape.radius,
                                              s2.density.value, s2.shape.radius);
}

}  // namespace sectio::potential
