#include "commands_bridge.h"

#include <memory>
#include <optional>

#include "pendular/v1/bridge.grpc.pb.h"
#include "units.h"

namespace pendular::client {

namespace v1 = pendular::v1;

namespace {

// The pair and suction flags shared by every bridge command. A user gives
// either the dimensionless pair (--r, --ustar) or the dimensional one
// (--r1, --r2, --suction, optionally --gamma), never a mix.
struct PairFlags {
  double theta_deg = 0;
  std::optional<double> r, ustar;
  std::optional<std::string> r1, r2, suction, gamma;

  void add(CLI::App* cmd) {
    cmd->add_option("--theta", theta_deg, "Contact angle θ in degrees, [0, 90)")->required();
    cmd->add_option("--r", r, "Radius ratio r = R2/R1 >= 1 (dimensionless input)");
    cmd->add_option("--ustar", ustar, "Dimensionless suction u* = u_c R2/γ >= 0");
    cmd->add_option("--r1", r1, "Radius of one sphere, with unit: m, mm, um (dimensional input)");
    cmd->add_option("--r2", r2, "Radius of the other sphere, with unit: m, mm, um");
    cmd->add_option("--suction", suction, "Suction u_c with unit: Pa, kPa, MPa");
    cmd->add_option("--gamma", gamma, "Surface tension γ with unit (N/m, mN/m), e.g. 0.073N/m (default 0.073 N/m)");
  }

  bool dimensional() const { return r1 || r2 || suction || gamma; }

  v1::BridgeConditions conditions() const {
    v1::BridgeConditions c;
    c.set_theta_deg(theta_deg);
    const bool dimless = r || ustar;
    if (dimless && dimensional())
      throw units::UnitError("give either --r and --ustar, or --r1, --r2 and --suction, not both");
    if (dimensional()) {
      if (!r1 || !r2 || !suction)
        throw units::UnitError("dimensional input needs all of --r1, --r2 and --suction (and optionally --gamma)");
      auto* d = c.mutable_dimensional();
      d->set_r1_m(units::parse_length_m(*r1, "--r1"));
      d->set_r2_m(units::parse_length_m(*r2, "--r2"));
      d->set_suction_pa(units::parse_pressure_pa(*suction, "--suction"));
      d->set_gamma_n_per_m(gamma ? units::parse_surface_tension_n_per_m(*gamma, "--gamma") : 0.073);
      if (d->gamma_n_per_m() <= 0) throw units::UnitError("--gamma must be > 0 N/m");
    } else {
      if (!r || !ustar) throw units::UnitError("give --r and --ustar (or --r1, --r2 and --suction)");
      c.mutable_dimensionless()->set_r(*r);
      c.mutable_dimensionless()->set_ustar(*ustar);
    }
    return c;
  }
};

std::unique_ptr<v1::BridgeService::Stub> stub(const Connection& conn) {
  return v1::BridgeService::NewStub(conn.channel);
}

}  // namespace

void add_bridge_commands(CLI::App& app, Context& ctx, std::function<int()>& action) {
  auto* bridge = app.add_subcommand("bridge", "Laplace–Young capillary bridges between two spheres (paper Section 2)");
  bridge->require_subcommand(1);

  // solve
  {
    auto* cmd = bridge->add_subcommand("solve", "One bridge for given r, θ, u* and filling angle δ1");
    auto flags = std::make_shared<PairFlags>();
    auto delta1 = std::make_shared<double>(0);
    auto method = std::make_shared<std::string>("fast");
    auto dz = std::make_shared<double>(2e-6);
    flags->add(cmd);
    cmd->add_option("--delta1", *delta1, "Half-filling angle δ1 on the small sphere, degrees, (0, 90 - θ]")->required();
    cmd->add_option("--method", *method, "fast (default) or reference (the paper's explicit scheme)")
        ->check(CLI::IsMember({"fast", "reference"}));
    cmd->add_option("--dz", *dz, "Step Δz* of the reference method")->capture_default_str();
    cmd->callback([&ctx, &action, flags, delta1, method, dz] {
      action = [&ctx, flags, delta1, method, dz] {
        v1::SolveBridgeRequest req;
        *req.mutable_conditions() = flags->conditions();
        req.set_delta1_deg(*delta1);
        req.mutable_solver()->set_method(*method);
        req.mutable_solver()->set_dz(*dz);
        auto conn = ctx.connection();
        v1::SolveBridgeResponse resp;
        auto c = conn.context();
        check(stub(conn)->Solve(c.get(), req, &resp), conn);
        if (resp.geometry().status() != "ok")
          throw CliError(kFailure, "no solution (" + resp.geometry().status() + "): " + resp.geometry().message());
        print_message(resp.bridge(), ctx.format(), *ctx.out);
        return int{kOk};
      };
    });
  }

  // at
  {
    auto* cmd = bridge->add_subcommand("at", "The stable bridge at a given distance, or none beyond rupture");
    auto flags = std::make_shared<PairFlags>();
    auto distance = std::make_shared<std::string>();
    flags->add(cmd);
    cmd->add_option("--distance", *distance,
                    "Distance d* = d/R2 (dimensionless), or d with a length unit (dimensional input)")
        ->required();
    cmd->callback([&ctx, &action, flags, distance] {
      action = [&ctx, flags, distance] {
        v1::AtDistanceRequest req;
        *req.mutable_conditions() = flags->conditions();
        if (units::has_length_unit(*distance)) {
          if (!flags->dimensional()) throw units::UnitError("--distance with a unit needs --r1, --r2 and --suction");
          req.set_distance_m(units::parse_length_m(*distance, "--distance"));
        } else {
          req.set_distance(units::parse_number(*distance, "--distance"));
          if (flags->dimensional())
            throw units::UnitError("--distance needs a length unit (m, mm, um) with dimensional input");
        }
        auto conn = ctx.connection();
        v1::AtDistanceResponse resp;
        auto c = conn.context();
        check(stub(conn)->AtDistance(c.get(), req, &resp), conn);
        if (resp.exists()) {
          print_message(resp.bridge(), ctx.format(), *ctx.out);
        } else {
          v1::NoBridge none;
          none.set_exists(false);
          none.set_rupture_distance(resp.rupture_distance());
          if (flags->dimensional()) {
            const auto& d = req.conditions().dimensional();
            none.set_rupture_distance_m(resp.rupture_distance() * std::max(d.r1_m(), d.r2_m()));
          }
          print_message(none, ctx.format(), *ctx.out);
          if (ctx.format() == Format::table) *ctx.err << "pendular: " << resp.message() << "\n";
        }
        return int{kOk};
      };
    });
  }

  // rupture
  {
    auto* cmd = bridge->add_subcommand("rupture", "Rupture distance d*_rupt (largest d* with a bridge) and its δ1");
    auto flags = std::make_shared<PairFlags>();
    flags->add(cmd);
    cmd->callback([&ctx, &action, flags] {
      action = [&ctx, flags] {
        v1::RuptureRequest req;
        *req.mutable_conditions() = flags->conditions();
        auto conn = ctx.connection();
        v1::RuptureResponse resp;
        auto c = conn.context();
        check(stub(conn)->Rupture(c.get(), req, &resp), conn);
        print_message(resp.rupture(), ctx.format(), *ctx.out);
        return int{kOk};
      };
    });
  }

  // sweep
  {
    auto* cmd = bridge->add_subcommand("sweep", "The configuration curve over δ1, each point stable, unstable or non-physical");
    auto flags = std::make_shared<PairFlags>();
    auto points = std::make_shared<int>(50);
    flags->add(cmd);
    cmd->add_option("--points", *points, "Number of δ1 values, [2, 100000]")->capture_default_str();
    cmd->callback([&ctx, &action, flags, points] {
      action = [&ctx, flags, points] {
        v1::SweepRequest req;
        *req.mutable_conditions() = flags->conditions();
        req.set_points(*points);
        auto conn = ctx.connection();
        v1::SweepResponse resp;
        auto c = conn.context();
        check(stub(conn)->Sweep(c.get(), req, &resp), conn);
        std::vector<const google::protobuf::Message*> rows;
        for (const auto& p : resp.points()) rows.push_back(&p);
        print_rows(rows, ctx.format(), *ctx.out);
        return int{kOk};
      };
    });
  }

  // compare
  {
    auto* cmd = bridge->add_subcommand("compare", "Closed forms (Pitois, Richefeu, Willett) against Laplace–Young at given V*, d*");
    auto theta = std::make_shared<double>(0);
    auto r = std::make_shared<double>(1);
    auto volume = std::make_shared<double>(0);
    auto distance = std::make_shared<double>(0);
    cmd->add_option("--theta", *theta, "Contact angle θ in degrees, [0, 90)")->required();
    cmd->add_option("--r", *r, "Radius ratio r = R2/R1 >= 1")->required();
    cmd->add_option("--volume", *volume, "Liquid volume V* = V/R2^3 > 0")->required();
    cmd->add_option("--distance", *distance, "Distance d* = d/R2 >= 0")->required();
    cmd->callback([&ctx, &action, theta, r, volume, distance] {
      action = [&ctx, theta, r, volume, distance] {
        v1::CompareRequest req;
        req.set_theta_deg(*theta);
        req.set_r(*r);
        req.set_volume(*volume);
        req.set_distance(*distance);
        auto conn = ctx.connection();
        v1::CompareResponse resp;
        auto c = conn.context();
        check(stub(conn)->Compare(c.get(), req, &resp), conn);
        if (ctx.format() == Format::json) {
          print_message(resp, ctx.format(), *ctx.out);
          return int{kOk};
        }
        v1::ModelComparison exact;
        exact.set_model("laplace-young");
        exact.set_force(resp.bridge().force());
        exact.set_in_validity_range(true);
        exact.set_validity("exact; u* = " + std::to_string(resp.ustar()));
        std::vector<const google::protobuf::Message*> rows{&exact};
        for (const auto& m : resp.models()) rows.push_back(&m);
        print_rows(rows, ctx.format(), *ctx.out);
        return int{kOk};
      };
    });
  }
}

}  // namespace pendular::client
