// aegsbfn/io.hpp - the io layer: checkpoints and monitor.csv logs.
#pragma once

#include "aegsbfn/io/atomic_file.hpp"
#include "aegsbfn/io/byte_reader.hpp"
#include "aegsbfn/io/byte_writer.hpp"
#include "aegsbfn/io/checkpoint_directory.hpp"
#include "aegsbfn/io/checkpoint_error.hpp"
#include "aegsbfn/io/checkpoint_file.hpp"
#include "aegsbfn/io/crc32.hpp"
#include "aegsbfn/io/file_system.hpp"
#include "aegsbfn/io/growth_serializer.hpp"
#include "aegsbfn/io/monitor_reader.hpp"
#include "aegsbfn/io/monitor_row.hpp"
#include "aegsbfn/io/monitor_writer.hpp"
#include "aegsbfn/io/network_checkpoint.hpp"
#include "aegsbfn/io/network_serializer.hpp"
