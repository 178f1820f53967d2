#pragma once
// The accelerator's classes, declared only: headers that take an EmbreeScene by reference
// include this, so that Embree's own header stays in the files that trace rays.

namespace penumbra {

class EmbreeDevice;
class EmbreeScene;

}  // namespace penumbra
