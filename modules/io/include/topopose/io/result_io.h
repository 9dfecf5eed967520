/** \file result_io.h
 * \brief Frame results as JSON, exactly FORMATS.md section 3, written
 * atomically; and the reader the evaluation and the renderer use.
 */
#pragma once

#include "topopose/common/result.h"

#include <nlohmann/json.hpp>

#include <string>

namespace topopose::io {

/** \brief The JSON of a frame result, key for key as FORMATS.md section 3. */
nlohmann::ordered_json resultToJson(const FrameResult& result);
/** \brief Parses a result object; throws InputError naming `source` and the
 * key at fault. */
FrameResult resultFromJson(const nlohmann::ordered_json& j, const std::string& source);

/** \brief Reads a result file OUT/frames/F.json (InputError when missing or
 * invalid). */
FrameResult readResult(const std::string& path);
/** \brief Writes the result file whole or not at all (temporary name, rename). */
void writeResult(const FrameResult& result, const std::string& path);

/** \brief Reads a JSON file; InputError naming it when unreadable or not JSON. */
nlohmann::ordered_json readJsonFile(const std::string& path);
/** \brief Writes JSON (indented) atomically. */
void writeJsonFile(const nlohmann::ordered_json& j, const std::string& path);

}  // namespace topopose::io
