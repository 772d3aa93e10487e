// Soft omnidirectional shadow [talk]: the character seen from the carried light writes alpha 0
// into the radiance cube (cleared to alpha 1); the pass's colour_mask keeps the RGB.
out vec4 fragColor;

void main() {
    fragColor = vec4(0.0);
}
