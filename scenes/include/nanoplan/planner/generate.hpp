#pragma once
/// \file Forwards to the scene generator's own module, kept for consumers of nanoplan 0.1.
#include <nanoplan/scenes/generate.hpp>
