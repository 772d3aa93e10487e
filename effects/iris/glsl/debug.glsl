// Debug views of the eye (TECHNIQUES §3 oracles read them back as float); the skin goes grey and
// the tone map passes them through unchanged.
#ifndef IRIS_DEBUG_GLSL
#define IRIS_DEBUG_GLSL
uniform int debugView = 0;  // @enum(Final, "Refracted direction", "Iris uv", Fresnel, "Limbus blend", "Traced hit q", "Shadow from q", "Shadow from p", "Shadow p vs q", Specular, "Iris albedo", "Sclera veins") @group("Debug")
#endif
