#include "commands_table.h"

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>

#include "pendular/v1/tables.grpc.pb.h"
#include "units.h"

namespace pendular::client {

namespace v1 = pendular::v1;

namespace {

std::unique_ptr<v1::TableService::Stub> stub(const Connection& conn) { return v1::TableService::NewStub(conn.channel); }

// Parses "lo:hi" of plain numbers.
std::pair<double, double> parse_range(const std::string& text, const std::string& flag) {
  auto colon = text.find(':');
  if (colon == std::string::npos) throw units::UnitError(flag + " must be MIN:MAX, got '" + text + "'");
  return {units::parse_number(text.substr(0, colon), flag), units::parse_number(text.substr(colon + 1), flag)};
}

}  // namespace

void add_table_commands(CLI::App& app, Context& ctx, std::function<int()>& action) {
  auto* table = app.add_subcommand("table", "Scene bridge tables: built once, cached by the daemon, interpolated by DEM");
  table->require_subcommand(1);

  // build
  {
    auto* cmd = table->add_subcommand("build", "Build (or find in the cache) the table a scene needs");
    struct Flags {
      double theta = 0;
      std::string rmin, rmax, suction;
      std::optional<std::string> gamma;
      double accuracy = 1e-4;
      bool blanket = false;
    };
    auto f = std::make_shared<Flags>();
    cmd->add_option("--theta", f->theta, "Contact angle θ in degrees")->required();
    cmd->add_option("--rmin", f->rmin, "Smallest particle radius, with unit: m, mm, um")->required();
    cmd->add_option("--rmax", f->rmax, "Largest particle radius, with unit: m, mm, um")->required();
    cmd->add_option("--suction", f->suction, "Suction u_c with unit (Pa, kPa, MPa), or a list: 20kPa,300kPa");
    cmd->add_option("--gamma", f->gamma, "Surface tension γ with unit (N/m, mN/m), e.g. 0.073N/m (default 0.073 N/m)");
    cmd->add_option("--accuracy", f->accuracy, "Target max relative error of F* and V*")->capture_default_str();
    cmd->add_flag("--blanket", f->blanket,
                  "The paper's blanket domain (r in [1, rmax/rmin], u* from 0 to where the contact bridge's mean filling "
                  "angle is 1 degree) instead of the scene's");
    cmd->callback([&ctx, &action, f] {
      action = [&ctx, f] {
        v1::BuildTableRequest req;
        auto* s = req.mutable_spec();
        s->set_theta_deg(f->theta);
        s->set_rmin_m(units::parse_length_m(f->rmin, "--rmin"));
        s->set_rmax_m(units::parse_length_m(f->rmax, "--rmax"));
        if (!f->suction.empty())
          for (double p : units::parse_pressure_list_pa(f->suction, "--suction")) s->add_suctions_pa(p);
        if (!f->blanket && s->suctions_pa_size() == 0)
          throw units::UnitError("--suction is required unless --blanket is given");
        s->set_gamma_n_per_m(f->gamma ? units::parse_surface_tension_n_per_m(*f->gamma, "--gamma") : 0.073);
        s->set_rel_accuracy(f->accuracy);
        s->set_blanket(f->blanket);
        auto conn = ctx.connection();
        auto c = conn.context();
        auto reader = stub(conn)->BuildTable(c.get(), req);
        v1::BuildTableEvent ev;
        std::optional<v1::TableBuildSummary> done;
        const bool tty = ::isatty(2);
        while (reader->Read(&ev)) {
          if (ev.has_done()) {
            done = ev.done();
          } else if (tty) {
            *ctx.err << "\rbuilding table: " << static_cast<int>(ev.progress() * 100) << " %" << std::flush;
          }
        }
        if (tty) *ctx.err << "\r                      \r" << std::flush;
        check(reader->Finish(), conn);
        if (!done) throw CliError(kFailure, "pendulard ended the build without a result");
        print_message(*done, ctx.format(), *ctx.out);
        return int{kOk};
      };
    });
  }

  // list
  {
    auto* cmd = table->add_subcommand("list", "Tables in the daemon's store");
    cmd->callback([&ctx, &action] {
      action = [&ctx] {
        auto conn = ctx.connection();
        auto c = conn.context();
        v1::ListTablesResponse resp;
        check(stub(conn)->ListTables(c.get(), {}, &resp), conn);
        std::vector<const google::protobuf::Message*> rows;
        for (const auto& t : resp.tables()) rows.push_back(&t);
        print_rows(rows, ctx.format(), *ctx.out);
        return int{kOk};
      };
    });
  }

  // query
  {
    auto* cmd = table->add_subcommand("query", "The stable bridge at (r, u*, d*), from a built table");
    auto id = std::make_shared<std::string>();
    auto r = std::make_shared<double>(1), ustar = std::make_shared<double>(0), d = std::make_shared<double>(0);
    cmd->add_option("ID", *id, "Table id (from table build or table list)")->required();
    cmd->add_option("--r", *r, "Radius ratio r = R2/R1 >= 1")->required();
    cmd->add_option("--ustar", *ustar, "Dimensionless suction u* = u_c R2/γ")->required();
    cmd->add_option("--distance", *d, "Distance d* = d/R2 (negative: overlap, taken as contact)")->required();
    cmd->callback([&ctx, &action, id, r, ustar, d] {
      action = [&ctx, id, r, ustar, d] {
        v1::QueryTableRequest req;
        req.set_id(*id);
        req.set_r(*r);
        req.set_ustar(*ustar);
        req.set_distance(*d);
        auto conn = ctx.connection();
        auto c = conn.context();
        v1::QueryTableResponse resp;
        check(stub(conn)->QueryTable(c.get(), req, &resp), conn);
        if (resp.exists()) {
          print_message(resp.bridge(), ctx.format(), *ctx.out);
        } else {
          v1::NoBridge none;
          none.set_exists(false);
          none.set_rupture_distance(resp.rupture_distance());
          // Not beyond rupture: the bridge there would not be admissible (delta1 > 90 - theta).
          if (resp.status() == "no_admissible_bridge") none.set_reason(resp.status());
          print_message(none, ctx.format(), *ctx.out);
        }
        return int{kOk};
      };
    });
  }

  // export
  {
    auto* cmd = table->add_subcommand("export", "Write a table as CSV, or as Yade's capillary files M(r=...)");
    struct Flags {
      std::string id, format = "csv", dir, ustar_range;
      int ustar_points = 101, distance_points = 50;
    };
    auto f = std::make_shared<Flags>();
    cmd->add_option("ID", f->id, "Table id")->required();
    cmd->add_option("--format", f->format, "csv or yade")->check(CLI::IsMember({"csv", "yade"}))->capture_default_str();
    cmd->add_option("--dir", f->dir, "Directory to write into (created if missing)")->required();
    cmd->add_option("--ustar-range", f->ustar_range,
                    "yade: suctions u* to export, MIN:MAX (default: the table's range widened by 1 % each side)");
    cmd->add_option("--ustar-points", f->ustar_points, "yade: number of suctions")->capture_default_str();
    cmd->add_option("--distance-points", f->distance_points, "yade: distance groups per file")->capture_default_str();
    cmd->callback([&ctx, &action, f] {
      action = [&ctx, f] {
        v1::ExportTableRequest req;
        req.set_id(f->id);
        req.set_format(f->format);
        if (!f->ustar_range.empty()) {
          auto [lo, hi] = parse_range(f->ustar_range, "--ustar-range");
          req.set_ustar_min(lo);
          req.set_ustar_max(hi);
        }
        req.set_ustar_points(f->ustar_points);
        req.set_distance_points(f->distance_points);
        auto conn = ctx.connection();
        auto c = conn.context();
        v1::ExportTableResponse resp;
        check(stub(conn)->ExportTable(c.get(), req, &resp), conn);
        std::error_code ec;
        std::filesystem::create_directories(f->dir, ec);
        if (ec) throw CliError(kUsage, "--dir " + f->dir + " cannot be created: " + ec.message());
        for (const auto& file : resp.files()) {
          const auto path = std::filesystem::path(f->dir) / file.name();
          std::ofstream out(path, std::ios::binary);
          out << file.content();
          if (!out) throw CliError(kFailure, "cannot write " + path.string());
          *ctx.out << path.string() << "\n";
        }
        // Yade gives V = F = 0 beyond its files' uc* rows: say which suctions they cover.
        if (f->format == "yade") {
          char line[256];
          std::snprintf(line, sizeof line, "uc* rows cover [%.10g, %.10g]; the table covers u* in [%.10g, %.10g]\n",
                        resp.ustar_min(), resp.ustar_max(), resp.table_ustar_min(), resp.table_ustar_max());
          *ctx.err << line;
        }
        return int{kOk};
      };
    });
  }
}

}  // namespace pendular::client
