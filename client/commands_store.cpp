#include "commands_store.h"

#include <zlib.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "pendular/v1/store.grpc.pb.h"

namespace pendular::client {

namespace v1 = pendular::v1;

void add_store_commands(CLI::App& app, Context& ctx, std::function<int()>& action) {
  auto* backup = app.add_subcommand(
      "backup",
      "Write a consistent copy of the daemon's store to OUT, here (the daemon keeps serving); restore it with "
      "`pendulard --data-dir DIR --restore OUT`");
  static std::string out_path;
  static bool force = false;
  backup->add_option("OUT", out_path, "File to write (SQLite database)")->required();
  backup->add_flag("--force", force, "Replace OUT if it exists");
  backup->callback([&] {
    action = [&] {
      namespace fs = std::filesystem;
      if (fs::exists(out_path) && !force)
        throw CliError(kUsage, out_path + " exists; pass --force to replace it");
      const std::string partial = out_path + ".partial";
      auto conn = ctx.connection();
      auto stub = v1::StoreService::NewStub(conn.channel);
      // The whole copy streams under one deadline: give big stores room.
      auto c = conn.context();
      c->set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(static_cast<long long>(
                                                             std::max(600.0, ctx.timeout_s))));
      std::ofstream file(partial, std::ios::binary | std::ios::trunc);
      if (!file) throw CliError(kUsage, "cannot write " + partial);
      auto reader = stub->Backup(c.get(), v1::BackupRequest{});
      v1::BackupChunk chunk, last;
      uLong crc = crc32(0L, Z_NULL, 0);
      std::int64_t bytes = 0;
      bool got_last = false;
      while (reader->Read(&chunk)) {
        const auto& d = chunk.data();
        file.write(d.data(), static_cast<std::streamsize>(d.size()));
        crc = crc32(crc, reinterpret_cast<const Bytef*>(d.data()), static_cast<uInt>(d.size()));
        bytes += static_cast<std::int64_t>(d.size());
        if (chunk.last()) {
          last = chunk;
          got_last = true;
        }
      }
      const grpc::Status st = reader->Finish();
      file.close();
      auto fail = [&](const std::string& why) {
        std::error_code ec;
        fs::remove(partial, ec);
        throw CliError(kFailure, why);
      };
      if (!st.ok()) {
        std::error_code ec;
        fs::remove(partial, ec);
        check(st, conn);
      }
      if (!file) fail("cannot write " + partial + " (disk full?)");
      if (!got_last) fail("the backup stream ended early; nothing written");
      if (bytes != last.total_bytes() || static_cast<std::uint32_t>(crc) != last.crc32())
        fail("the backup arrived damaged (" + std::to_string(bytes) + " of " + std::to_string(last.total_bytes()) +
             " bytes, CRC mismatch); nothing written");
      std::error_code ec;
      fs::rename(partial, out_path, ec);
      if (ec) fail("cannot rename " + partial + " to " + out_path + ": " + ec.message());
      v1::BackupDone done;
      done.set_path(fs::absolute(out_path).lexically_normal().string());
      done.set_bytes(bytes);
      done.set_store_id(last.store_id());
      done.set_schema_version(last.schema_version());
      print_message(done, ctx.format(), *ctx.out);
      return int{kOk};
    };
  });
}

}  // namespace pendular::client
