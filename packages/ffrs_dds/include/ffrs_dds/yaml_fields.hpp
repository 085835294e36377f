/**
 * @file yaml_fields.hpp
 * @brief The DDS parts of the components' strict YAML configurations (QoS blocks, topic names)
 *        on top of the generic reader of ffrs_io/yaml_fields.hpp.
 */
#pragma once

#include <string>

#include "ffrs_dds/dds.hpp"
#include "ffrs_io/yaml_fields.hpp"

namespace ffrs::dds::yaml {

// The generic strict reader (read_map, number, boolean, text, section, parse_text, load_file).
using namespace ffrs::io::yaml;

/// @brief {reliability: reliable|best_effort, durability: volatile|transient_local, depth: N}.
Setter qos_block(QosSpec* q);

/// @brief Letters, digits, '_' and '/', not empty, no leading or trailing '/'.
bool valid_topic_name(const std::string& s);

}  // namespace ffrs::dds::yaml
