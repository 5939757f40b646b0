// Experiment specs at the service boundary: defaults, explicit zeros,
// field-naming validation. (The Mohr–Coulomb fits are core's: tests/core/experiments.)
#include "experiment_spec.h"
#include "experiments/validate.h"

#include <gtest/gtest.h>

#include <google/protobuf/descriptor.h>

#include <cmath>
#include <functional>
#include <map>
#include <random>
#include <string>
#include <vector>

namespace {

using pendular::server::ExperimentLimits;
using pendular::server::validate;
using pendular::server::with_defaults;
namespace v1 = pendular::v1;

v1::ExperimentSpec triaxial() {
  v1::ExperimentSpec s;
  s.mutable_triaxial();
  return s;
}

TEST(ExperimentSpec, DefaultsFollowTheIssueAndTable1) {
  auto s = with_defaults(triaxial());
  EXPECT_EQ(s.scene().particles(), 2000);
  EXPECT_DOUBLE_EQ(s.scene().material().young_pa(), 50e6);
  EXPECT_DOUBLE_EQ(s.scene().material().stiffness_ratio(), 0.5);
  EXPECT_DOUBLE_EQ(s.scene().material().friction_deg(), 30);
  EXPECT_DOUBLE_EQ(s.triaxial().confining_pa(), 20e3);
  EXPECT_DOUBLE_EQ(s.triaxial().max_axial_strain(), 0.2);
  EXPECT_DOUBLE_EQ(s.triaxial().inertial_number(), 1e-3);
  EXPECT_EQ(s.fluid().menisci(), "dry");
  EXPECT_EQ(s.triaxial().wetting(), "before_loading");
  EXPECT_FALSE(validate(s, ExperimentLimits{}).has_value());
}

// The sample presets: the default is the paper's calibrated one; each preset's friction is core's
// (experiments/preparation.h), stated in the spec as run, and that spec validates again as it is.
TEST(ExperimentSpec, PreparationPresetsResolveToCoresCompactionFriction) {
  namespace ex = pendular::experiments;
  const std::pair<const char*, ex::Preparation> presets[] = {
      {"", ex::Preparation::paper}, {"paper", ex::Preparation::paper},
      {"dense", ex::Preparation::dense}, {"loose", ex::Preparation::loose}};
  for (const auto& [name, preset] : presets) {
    auto in = triaxial();
    if (*name) in.mutable_preparation()->set_preset(name);
    const auto s = with_defaults(in);
    EXPECT_EQ(s.preparation().preset(), ex::to_string(preset)) << name;
    ASSERT_TRUE(s.preparation().has_compaction_friction_deg()) << name;
    EXPECT_EQ(s.preparation().compaction_friction_deg(), *ex::preset_compaction_friction_deg(preset)) << name;
    EXPECT_FALSE(validate(s, ExperimentLimits{}).has_value()) << name;
    EXPECT_FALSE(validate(with_defaults(s), ExperimentLimits{}).has_value()) << name;
    const auto core = pendular::server::to_triaxial(s).preparation;
    EXPECT_EQ(core.preset, preset) << name;
    EXPECT_EQ(ex::effective_compaction_friction_deg(core), *ex::preset_compaction_friction_deg(preset)) << name;
  }
  EXPECT_EQ(ex::preset_compaction_friction_deg(ex::Preparation::dense), 0.0);
  EXPECT_EQ(ex::preset_compaction_friction_deg(ex::Preparation::loose), 30.0);
  EXPECT_LT(*ex::preset_compaction_friction_deg(ex::Preparation::paper), 30.0);
  // A preset given with another friction contradicts it; custom without one has none.
  auto both = triaxial();
  both.mutable_preparation()->set_preset("paper");
  both.mutable_preparation()->set_compaction_friction_deg(7);
  auto e = validate(with_defaults(both), ExperimentLimits{});
  ASSERT_TRUE(e.has_value());
  EXPECT_EQ(e->field, "preparation.compaction_friction_deg");
  EXPECT_NE(e->message.find("paper"), std::string::npos) << e->message;
  auto custom = triaxial();
  custom.mutable_preparation()->set_preset("custom");
  e = validate(with_defaults(custom), ExperimentLimits{});
  ASSERT_TRUE(e.has_value());
  EXPECT_EQ(e->field, "preparation.compaction_friction_deg");
  auto unknown = triaxial();
  unknown.mutable_preparation()->set_preset("fluffy");
  e = validate(with_defaults(unknown), ExperimentLimits{});
  ASSERT_TRUE(e.has_value());
  EXPECT_EQ(e->field, "preparation.preset");
  EXPECT_NE(e->message.find("dense"), std::string::npos) << e->message;
}

// Wet by default (core/experiments/fluid_choice.h): a suction, an angle (even 0) or a suction path
// without a named mode is the paper's contacts_then_stretched; a named mode stays.
TEST(ExperimentSpec, ASuctionOrAnAngleWithoutAModeIsWet) {
  auto wet = triaxial();
  wet.mutable_fluid()->set_suction_pa(20e3);
  auto s = with_defaults(wet);
  EXPECT_EQ(s.fluid().menisci(), "contacts_then_stretched");
  EXPECT_FALSE(validate(s, ExperimentLimits{}).has_value());
  EXPECT_TRUE(pendular::server::to_triaxial(s).fluid.enabled);
  auto angle = triaxial();
  angle.mutable_fluid()->set_theta_deg(0);
  EXPECT_EQ(with_defaults(angle).fluid().menisci(), "contacts_then_stretched");
  const auto e = validate(with_defaults(angle), ExperimentLimits{});
  ASSERT_TRUE(e.has_value()) << "a wet test needs a suction";
  EXPECT_EQ(e->field, "fluid.suction_pa") << e->message;
  v1::ExperimentSpec path;
  path.mutable_swcc()->add_suctions_pa(1e3);
  EXPECT_EQ(with_defaults(path).fluid().menisci(), "contacts_then_stretched");
  wet.mutable_fluid()->set_menisci("contacts_only");
  EXPECT_EQ(with_defaults(wet).fluid().menisci(), "contacts_only");
  wet.mutable_fluid()->set_menisci("dry");
  const auto dry = validate(with_defaults(wet), ExperimentLimits{});
  ASSERT_TRUE(dry.has_value());
  EXPECT_EQ(dry->field, "fluid.menisci");
  EXPECT_NE(dry->message.find("fluid.suction_pa"), std::string::npos) << dry->message;
}

TEST(ExperimentSpec, WettingBeforeLoadingGivesADryPreparation) {
  auto in = triaxial();
  in.mutable_fluid()->set_menisci("contacts_then_stretched");
  in.mutable_fluid()->set_suction_pa(20e3);
  auto s = with_defaults(in);
  s.mutable_triaxial()->set_wetting("during_compaction");
  auto t = pendular::server::to_triaxial(s);
  EXPECT_EQ(t.wetting, pendular::experiments::Wetting::during_compaction);
  EXPECT_TRUE(t.preparation.fluid.enabled);
  s.mutable_triaxial()->set_wetting("before_loading");
  ASSERT_FALSE(validate(s, ExperimentLimits{}).has_value());
  t = pendular::server::to_triaxial(s);
  EXPECT_EQ(t.wetting, pendular::experiments::Wetting::before_loading);
  EXPECT_TRUE(t.fluid.enabled);
  EXPECT_FALSE(t.preparation.fluid.enabled);
  EXPECT_NO_THROW(pendular::experiments::validate(t));
  s.mutable_triaxial()->set_wetting("later");
  const auto e = validate(s, ExperimentLimits{});
  ASSERT_TRUE(e.has_value());
  EXPECT_EQ(e->field, "triaxial.wetting");
  EXPECT_NE(e->message.find("before_loading"), std::string::npos) << e->message;
}

TEST(ExperimentSpec, ExplicitZeroFrictionAndDampingAreKept) {
  auto in = triaxial();
  in.mutable_preparation()->set_compaction_friction_deg(0);
  in.mutable_scene()->mutable_material()->set_friction_deg(0);
  in.mutable_scene()->mutable_material()->set_local_damping(0);
  auto s = with_defaults(in);
  EXPECT_EQ(s.preparation().compaction_friction_deg(), 0);
  EXPECT_EQ(s.preparation().preset(), "custom") << "a friction given alone is a custom preparation";
  EXPECT_EQ(s.scene().material().friction_deg(), 0);
  EXPECT_EQ(s.scene().material().local_damping(), 0);
  EXPECT_EQ(pendular::server::to_triaxial(s).preparation.compaction_friction_deg.value_or(-1), 0);
  EXPECT_EQ(pendular::server::to_triaxial(s).preparation.preset, pendular::experiments::Preparation::custom);
}

TEST(ExperimentSpec, ValidationNamesTheFieldAndItsRange) {
  struct Case {
    std::function<void(v1::ExperimentSpec&)> edit;
    std::string field;
    bool resource;
  } cases[] = {
      {[](auto& s) { s.mutable_scene()->set_particles(10); }, "scene.particles", false},
      {[](auto& s) { s.mutable_scene()->set_particles(30000); }, "scene.particles", true},
      {[](auto& s) { s.mutable_triaxial()->set_max_axial_strain(std::nan("")); }, "triaxial.max_axial_strain", false},
      {[](auto& s) { s.mutable_triaxial()->set_confining_pa(-1); }, "triaxial.confining_pa", false},
      {[](auto& s) { s.mutable_scene()->mutable_material()->set_friction_deg(95); }, "scene.material.friction_deg", false},
      {[](auto& s) { s.mutable_fluid()->set_menisci("contacts_only"); }, "fluid.suction_pa", false},
      {[](auto& s) { s.mutable_fluid()->set_menisci("soggy"); }, "fluid.menisci", false},
      {[](auto& s) { s.mutable_outputs()->set_record_strain_interval(1e-6); }, "outputs.record_strain_interval", false},
      {[](auto& s) { s.mutable_outputs()->set_record_strain_interval(1e-4); }, "outputs.record_strain_interval", true},
      {[](auto& s) { s.mutable_scene()->mutable_psd()->add_curve()->set_diameter_m(1e-4); }, "scene.psd.curve", false},
      {[](auto& s) { s.clear_triaxial(); }, "protocol", false},
  };
  ExperimentLimits limits;
  limits.max_series_rows = 1000;  // 0.2 strain at 1e-4 per record is 2000 rows
  for (const auto& k : cases) {
    auto s = with_defaults(triaxial());
    k.edit(s);
    auto e = validate(s, limits);
    ASSERT_TRUE(e.has_value()) << k.field;
    EXPECT_EQ(e->field.rfind(k.field, 0), 0u) << e->field;
    EXPECT_NE(e->message.find(k.field), std::string::npos) << e->message;
    EXPECT_EQ(e->resource, k.resource) << k.field;
  }
}

v1::ExperimentSpec swcc(std::vector<double> suctions = {1e3, 5e3, 20e3}) {
  v1::ExperimentSpec s;
  s.mutable_fluid()->set_menisci("all_admissible");
  s.mutable_fluid()->set_theta_deg(20);
  for (double u : suctions) s.mutable_swcc()->add_suctions_pa(u);
  return s;
}

TEST(ExperimentSpec, SwccValidationNamesTheFieldAndItsRange) {
  struct Case {
    std::function<void(v1::ExperimentSpec&)> edit;
    std::string field;
    std::string range;
    bool resource;
  } cases[] = {
      {[](auto& s) { s.mutable_swcc()->clear_suctions_pa(); }, "swcc.suctions_pa", "1 to 1000 path points", false},
      {[](auto& s) { s.mutable_swcc()->set_suctions_pa(1, -2e3); }, "swcc.suctions_pa[1]", "(0, 1e+08] Pa", false},
      {[](auto& s) { s.mutable_swcc()->set_suctions_pa(2, std::nan("")); }, "swcc.suctions_pa[2]", "(0, 1e+08] Pa",
       false},
      {[](auto& s) { s.mutable_swcc()->set_suctions_pa(0, 0); }, "swcc.suctions_pa[0]", "(0, 1e+08] Pa", false},
      {[](auto& s) { s.mutable_swcc()->set_suctions_pa(0, 2e8); }, "swcc.suctions_pa[0]", "(0, 1e+08] Pa", false},
      {[](auto& s) {
         for (int i = 0; i < 70; ++i) s.mutable_swcc()->add_suctions_pa(1e3 * (i + 30));
       },
       "swcc.suctions_pa", "at most 64 distinct", false},
      {[](auto& s) {
         for (int i = 0; i < 600; ++i) s.mutable_swcc()->add_suctions_pa(1e3);
       },
       "swcc.suctions_pa", "result limit", true},
      {[](auto& s) {
         for (int i = 0; i < 1001; ++i) s.mutable_swcc()->add_suctions_pa(1e3);
       },
       "swcc.suctions_pa", "1 to 1000 path points", false},
      {[](auto& s) { s.mutable_fluid()->set_suction_pa(5e3); }, "fluid.suction_pa", "must be 0", false},
      // u* = u_c Rmax / gamma <= 2e4 (the table builder's bound) at Rmax = 0.0435 mm: 33.56 MPa.
      {[](auto& s) { s.mutable_swcc()->set_suctions_pa(2, 5e7); }, "swcc.suctions_pa[2]", "(0, 3.356e+07] Pa",
       false},
      {[](auto& s) { s.mutable_fluid()->set_theta_deg(88); }, "fluid.theta_deg", "[0, 85] deg", false},
      {[](auto& s) { s.mutable_swcc()->set_pressure_pa(50); }, "swcc.pressure_pa", "[100, 1e+07] Pa", false},
      {[](auto& s) { s.mutable_fluid()->set_menisci("dry"); }, "fluid.menisci", "contacts_only", false},
      {[](auto& s) { s.mutable_fluid()->set_theta_deg(95); }, "fluid.theta_deg", "[0, 90", false},
  };
  ExperimentLimits limits;
  limits.max_series_rows = 500;
  for (const auto& k : cases) {
    auto s = with_defaults(swcc());
    k.edit(s);
    auto e = validate(s, limits);
    ASSERT_TRUE(e.has_value()) << k.field;
    EXPECT_EQ(e->field, k.field) << e->message;
    EXPECT_NE(e->message.find(k.field), std::string::npos) << e->message;
    EXPECT_NE(e->message.find(k.range), std::string::npos) << e->message;
    EXPECT_EQ(e->resource, k.resource) << k.field;
  }
}

TEST(ExperimentSpec, SwccNeedsNoFluidSuctionAndConvertsToADryPreparedPath) {
  auto s = with_defaults(swcc({20e3, 5e3, 5e3, 1e3}));
  EXPECT_DOUBLE_EQ(s.swcc().pressure_pa(), 10e3);  // the issue's p = 10 kPa
  // fluid.suction_pa is not required for a path.
  EXPECT_FALSE(validate(s, ExperimentLimits{}).has_value());
  const auto w = pendular::server::to_swcc(s);
  EXPECT_EQ(w.suctions_pa, (std::vector<double>{20e3, 5e3, 5e3, 1e3}));  // path order kept
  EXPECT_DOUBLE_EQ(w.pressure_pa, 10e3);
  EXPECT_TRUE(w.fluid.enabled);
  EXPECT_EQ(w.fluid.menisci, pendular::capillary::MeniscusMode::all_admissible);
  EXPECT_DOUBLE_EQ(w.fluid.contact_angle_deg, 20);
  EXPECT_DOUBLE_EQ(w.fluid.surface_tension_n_per_m, 0.073);
  EXPECT_FALSE(w.preparation.fluid.enabled);
  EXPECT_EQ(w.preparation.sample.particles, 2000u);
  EXPECT_NO_THROW(pendular::experiments::validate(w));  // what run_swcc checks first
}

// The specs issue 13 found accepted at submit and failed in the worker, and the domains that
// differed between layers: each is now refused at submit, naming the field, its range and the value.
TEST(ExperimentSpec, WhatTheWorkerRefusedIsRefusedAtSubmit) {
  struct Case {
    std::function<void(v1::ExperimentSpec&)> edit;
    std::string field, range, got;
  } cases[] = {
      {[](auto& s) { s.mutable_outputs()->set_record_strain_interval(0.3); }, "outputs.record_strain_interval",
       "[1e-05, 0.2]", "0.3"},
      {[](auto& s) {
         auto* c = s.mutable_scene()->mutable_psd();
         auto* a = c->add_curve();
         a->set_diameter_m(5e-5);
         a->set_passing_fraction(0.1);
         auto* b = c->add_curve();
         b->set_diameter_m(1e-4);
         b->set_passing_fraction(1);
       },
       "scene.psd.curve[0].passing_fraction", "0", "0.1"},
      {[](auto& s) {
         s.mutable_fluid()->set_menisci("contacts_only");
         s.mutable_fluid()->set_suction_pa(5e7);  // u* = 3e4 at the largest sphere
       },
       "fluid.suction_pa", "(0, 3.356e+07] Pa", "50000000 Pa"},
      {[](auto& s) { s.mutable_scene()->mutable_material()->set_stiffness_ratio(5); }, "scene.material.stiffness_ratio",
       "[0, 1]", "5"},
      {[](auto& s) {
         s.mutable_fluid()->set_menisci("contacts_only");
         s.mutable_fluid()->set_suction_pa(2e4);
         s.mutable_fluid()->set_theta_deg(88);
       },
       "fluid.theta_deg", "[0, 85] deg", "88"},
      {[](auto& s) {
         s.mutable_fluid()->set_menisci("contacts_only");
         s.mutable_fluid()->set_suction_pa(2e4);
         s.mutable_fluid()->set_gamma_n_per_m(5);
       },
       "fluid.gamma_n_per_m", "(0, 1] N/m", "5"},
      // A wet request is never run dry: dry named with a suction or an angle is refused, naming the
      // mode (the message names the other field too).
      {[](auto& s) { s.mutable_fluid()->set_suction_pa(2e4); }, "fluid.menisci", "{contacts_only", "dry"},
      {[](auto& s) { s.mutable_fluid()->set_theta_deg(20); }, "fluid.menisci", "{contacts_only", "dry"},
      {[](auto& s) { s.mutable_preparation()->set_pressure_pa(5e4); }, "preparation.pressure_pa", "0 or", "50000 Pa"},
      {[](auto& s) { s.mutable_scene()->set_particles(-5); }, "scene.particles", "[50, 2000000]", "-5"},
      {[](auto& s) { s.mutable_fluid()->set_theta_deg(std::nan("")); }, "fluid.theta_deg", "[0, 90) deg", "nan"},
      // 50 spheres to 0.5 axial strain: the cell would become thinner than the neighbour reach.
      {[](auto& s) {
         s.mutable_scene()->set_particles(50);
         s.mutable_triaxial()->set_max_axial_strain(0.5);
       },
       "scene.particles", "[", "50"},
  };
  for (const auto& k : cases) {
    auto s = with_defaults(triaxial());
    k.edit(s);
    auto e = validate(s, ExperimentLimits{});
    ASSERT_TRUE(e.has_value()) << k.field;
    EXPECT_EQ(e->field, k.field) << e->message;
    EXPECT_FALSE(e->resource) << e->message;
    EXPECT_EQ(e->range.rfind(k.range, 0), 0u) << e->range << " | " << e->message;
    EXPECT_EQ(e->got, k.got) << e->message;
    EXPECT_EQ(e->message.rfind(k.field + " must be", 0), 0u) << e->message;
  }
  // Isotropic and swcc record no strain series: an interval set for them is refused, not ignored.
  v1::ExperimentSpec iso;
  iso.mutable_isotropic();
  iso.mutable_outputs()->set_record_strain_interval(0.01);
  const auto e = validate(with_defaults(iso), ExperimentLimits{});
  ASSERT_TRUE(e.has_value());
  EXPECT_EQ(e->field, "outputs.record_strain_interval");
}

// Every numeric field of a spec, set to NaN or to an absurd value in a valid spec, is refused with
// that field named: walks the spec's descriptor, so a new field is covered without editing this.
TEST(ExperimentSpec, EveryInvalidFieldIsNamed) {
  namespace pb = google::protobuf;
  struct Leaf {
    std::string path;
    std::vector<const pb::FieldDescriptor*> chain;
  };
  std::vector<Leaf> leaves;
  std::function<void(const pb::Descriptor*, std::string, std::vector<const pb::FieldDescriptor*>)> walk =
      [&](const pb::Descriptor* d, std::string prefix, std::vector<const pb::FieldDescriptor*> chain) {
        for (int i = 0; i < d->field_count(); ++i) {
          const auto* f = d->field(i);
          auto c = chain;
          c.push_back(f);
          if (f->cpp_type() == pb::FieldDescriptor::CPPTYPE_MESSAGE) {
            if (!f->is_repeated()) walk(f->message_type(), prefix + f->name() + ".", c);
          } else if (f->cpp_type() == pb::FieldDescriptor::CPPTYPE_DOUBLE) {
            leaves.push_back({prefix + f->name(), c});
          }
        }
      };
  walk(v1::ExperimentSpec::descriptor(), "", {});
  ASSERT_GT(leaves.size(), 15u);
  auto base = [](const std::string& path) {
    v1::ExperimentSpec s;
    if (path.rfind("isotropic.", 0) == 0) {
      s.mutable_isotropic();
    } else if (path.rfind("swcc.", 0) == 0) {
      s = swcc();
    } else {
      s.mutable_triaxial();
      if (path.rfind("fluid.", 0) == 0) {
        s.mutable_fluid()->set_menisci("contacts_only");
        s.mutable_fluid()->set_suction_pa(2e4);
      }
    }
    return s;
  };
  int checked = 0;
  for (const auto& leaf : leaves) {
    for (double bad : {std::nan(""), -1e300, 1e300}) {
      v1::ExperimentSpec s = base(leaf.path);
      pb::Message* m = &s;
      for (std::size_t k = 0; k + 1 < leaf.chain.size(); ++k)
        m = m->GetReflection()->MutableMessage(m, leaf.chain[k]);
      const auto* f = leaf.chain.back();
      if (f->is_repeated())
        m->GetReflection()->AddDouble(m, f, bad);
      else
        m->GetReflection()->SetDouble(m, f, bad);
      const auto e = validate(with_defaults(s), ExperimentLimits{});
      ASSERT_TRUE(e.has_value()) << leaf.path << " = " << bad << " was accepted";
      EXPECT_EQ(e->field.rfind(leaf.path, 0), 0u) << leaf.path << " = " << bad << ": " << e->message;
      EXPECT_FALSE(e->got.empty()) << e->message;
      EXPECT_FALSE(e->range.empty()) << e->message;
      ++checked;
    }
  }
  EXPECT_EQ(checked, static_cast<int>(3 * leaves.size()));
}

// A spec that passes validation runs: a bounded, seeded sample of random specs (each field drawn
// over a range wider than its domain, so both sides are hit) through with_defaults and validate;
// every accepted one must pass core's checks and construct everything the worker constructs
// (experiments::dry_run: loose cloud, scene, neighbour list, table spec), and a few small dry ones
// run for real.
TEST(ExperimentSpec, ASpecThatPassesValidationRuns) {
  std::mt19937_64 rng(13), preset_rng(17);
  auto u = [&](double lo, double hi) { return lo + (hi - lo) * static_cast<double>(rng() >> 11) / 9007199254740992.0; };
  auto logu = [&](double lo, double hi) { return std::exp(u(std::log(lo), std::log(hi))); };
  ExperimentLimits limits;
  limits.max_particles = 3000;
  int accepted = 0, refused = 0, ran = 0;
  std::map<std::string, int> refused_by_field;
  for (int i = 0; i < 400; ++i) {
    v1::ExperimentSpec s;
    const int kind = static_cast<int>(rng() % 3);
    auto* sc = s.mutable_scene();
    sc->set_particles(static_cast<int>(logu(20, 4000)));
    sc->set_seed(rng() % 1000);
    if (rng() % 3 == 0) {  // a custom grading, sometimes wide, sometimes malformed
      const double dmin = logu(1e-6, 1e-3), ratio = logu(1.01, 40);
      const int pts = 2 + static_cast<int>(rng() % 3);
      for (int k = 0; k < pts; ++k) {
        auto* p = sc->mutable_psd()->add_curve();
        p->set_diameter_m(dmin * std::pow(ratio, k / double(pts - 1)));
        p->set_passing_fraction(k == pts - 1 ? (rng() % 10 ? 1.0 : 0.9) : (k == 0 ? 0.0 : u(0, 1)));
      }
    }
    auto* m = sc->mutable_material();
    if (rng() % 2) m->set_young_pa(logu(1e2, 1e13));
    if (rng() % 2) m->set_stiffness_ratio(u(0, 1.5));
    if (rng() % 2) m->set_friction_deg(u(0, 95));
    if (rng() % 2) m->set_local_damping(u(0, 1.1));
    auto* p = s.mutable_preparation();
    if (rng() % 2) p->set_compaction_friction_deg(u(0, 95));
    if (preset_rng() % 3 == 0) {  // its own stream: the other draws stay as they were
      static const char* presets[] = {"paper", "dense", "loose", "custom"};
      p->set_preset(presets[preset_rng() % 4]);
    }
    if (rng() % 2) p->set_stress_tolerance(logu(1e-5, 0.5));
    if (rng() % 2) p->set_unbalanced_threshold(logu(1e-6, 1));
    const bool wet = rng() % 2;
    if (wet || kind == 2) {
      static const char* modes[] = {"contacts_only", "contacts_then_stretched", "all_admissible"};
      s.mutable_fluid()->set_menisci(modes[rng() % 3]);
      s.mutable_fluid()->set_theta_deg(u(0, 95));
      if (kind != 2) s.mutable_fluid()->set_suction_pa(logu(10, 1e9));
      if (rng() % 4 == 0) s.mutable_fluid()->set_gamma_n_per_m(logu(1e-3, 5));
    }
    if (kind == 0) {
      auto* t = s.mutable_triaxial();
      t->set_confining_pa(logu(10, 1e8));
      t->set_max_axial_strain(u(0, 0.6));
      if (rng() % 2) t->set_inertial_number(logu(1e-7, 1));
      if (rng() % 2) s.mutable_outputs()->set_record_strain_interval(logu(1e-6, 0.5));
      if (wet && rng() % 2) t->set_wetting("during_compaction");
    } else if (kind == 1) {
      s.mutable_isotropic()->set_pressure_pa(logu(10, 1e8));
    } else {
      const int n = 1 + static_cast<int>(rng() % 5);
      for (int k = 0; k < n; ++k) s.mutable_swcc()->add_suctions_pa(logu(10, 1e9));
      s.mutable_swcc()->set_pressure_pa(logu(10, 1e8));
    }
    const v1::ExperimentSpec d = with_defaults(s);
    const auto e = validate(d, limits);
    if (e) {
      ++refused;
      ++refused_by_field[e->field];
      EXPECT_FALSE(e->field.empty());
      EXPECT_EQ(e->message.rfind(e->field, 0), 0u) << e->message;
      continue;
    }
    ++accepted;
    namespace ex = pendular::experiments;
    const std::string kind_name = pendular::server::kind_of(d);
    try {
      if (kind_name == "triaxial") {
        const auto t = pendular::server::to_triaxial(d);
        ex::validate(t);  // what run_triaxial checks first
        (void)ex::dry_run(t);
      } else if (kind_name == "isotropic") {
        const auto t = pendular::server::to_isotropic(d);
        ex::validate(t);
        (void)ex::dry_run(t);
      } else {
        const auto t = pendular::server::to_swcc(d);
        ex::validate(t);
        (void)ex::dry_run(t);
      }
    } catch (const std::exception& x) {
      ADD_FAILURE() << "spec passed validation but the worker would fail: " << x.what() << "\n" << d.DebugString();
    }
    // A real run for the first few small dry ones: a tiny compaction (and loading) to the end.
    if (ran < 3 && d.fluid().menisci() == "dry" && d.scene().particles() <= 300 && kind_name != "swcc") {
      ++ran;
      pendular::experiments::Observer quiet;
      if (kind_name == "triaxial") {
        auto t = pendular::server::to_triaxial(d);
        t.preparation.max_steps = 20000;  // bounded: converged or not, the run must not throw
        t.max_axial_strain = std::max(0.002, t.record_strain_interval);
        EXPECT_NO_THROW((void)ex::run_triaxial(t, quiet)) << d.DebugString();
      } else {
        auto t = pendular::server::to_isotropic(d);
        t.max_steps = 20000;
        EXPECT_NO_THROW((void)ex::run_isotropic(t, quiet)) << d.DebugString();
      }
    }
  }
  std::printf("%d accepted (%d run), %d refused over %zu fields\n", accepted, ran, refused, refused_by_field.size());
  // Both sides of the domains were sampled.
  EXPECT_EQ(ran, 3);
  EXPECT_GT(accepted, 40);
  EXPECT_GT(refused, 40);
  EXPECT_GT(refused_by_field.size(), 8u);
}

}  // namespace
