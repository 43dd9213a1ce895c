#pragma once
// Umbrella header: everything a user of cdbcm can name, in one include: the module headers
// (cdbcm/geometry.hpp, cdbcm/laws.hpp, ...), each of which includes every public header of its
// folder, and the top-level headers. detail/ headers are internals reached through them. The lists
// are kept by hand so that a new header is a deliberate addition, and
// tests/static/umbrella_check.cmake fails the suite when a public header is missing from its
// module header or a module header from this one.

#include "cdbcm/bcm.hpp"
#include "cdbcm/body.hpp"
#include "cdbcm/config.hpp"
#include "cdbcm/contact.hpp"
#include "cdbcm/error.hpp"
#include "cdbcm/geometry.hpp"
#include "cdbcm/io.hpp"
#include "cdbcm/laws.hpp"
#include "cdbcm/mill.hpp"
#include "cdbcm/random.hpp"
#include "cdbcm/restitution.hpp"
#include "cdbcm/simulation.hpp"
#include "cdbcm/solver.hpp"
#include "cdbcm/tessellation.hpp"
#include "cdbcm/version.hpp"
