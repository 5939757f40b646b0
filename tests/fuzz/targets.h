// The fuzz targets: BridgeTable::deserialize, the spec JSON path (protobuf JSON -> with_defaults ->
// validate -> what the worker constructs) and every RPC handler (a real in-process server on a free
// loopback port, with a real Store in a temporary directory). Each input is made from (seed, index).
#pragma once

#include <memory>

#include "driver.h"

namespace pendular::fuzz {

std::unique_ptr<Target> make_table_deserialize_target();
std::unique_ptr<Target> make_spec_json_target();
std::unique_ptr<Target> make_rpc_target();

}  // namespace pendular::fuzz
