#pragma once
/// \file Forwards to the model's own header, kept for consumers of nanoplan 0.1.
#include <nanoplan/model/model.hpp>
