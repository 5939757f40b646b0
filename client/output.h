// Output formats of the CLI. Every response is a protobuf message, so one
// printer, driven by reflection, serves all commands: JSON through
// protobuf's own JSON mapping (field names as in the .proto), and table and
// CSV from the same fields, so the three formats never disagree.
#pragma once

#include <google/protobuf/message.h>

#include <ostream>
#include <string>
#include <vector>

namespace pendular::client {

enum class Format { table, json, csv };

// Parses "table", "json" or "csv".
Format parse_format(const std::string& s);

// One message: a two-column table, a JSON object, or a CSV header plus row.
// `omit`: fields not to print (a protocol's summary leaves out another protocol's fields).
void print_message(const google::protobuf::Message& msg, Format fmt, std::ostream& out,
                   const std::vector<std::string>& omit = {});

// Several messages of one type: a table with a header, a JSON array, or CSV rows.
void print_rows(const std::vector<const google::protobuf::Message*>& rows, Format fmt, std::ostream& out);

// The JSON text of a message, with proto field names and default values printed; an unset
// optional field is left out (the documented "where known" fields).
std::string to_json(const google::protobuf::Message& msg);
// The same with every unset optional scalar as null (nested messages too): for results where
// "not estimated" must be visible as such (the campaign summary), never a 0 or a missing key.
std::string to_json_with_nulls(const google::protobuf::Message& msg);

}  // namespace pendular::client
