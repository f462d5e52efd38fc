#include "scene/fractal_library.h"

namespace rm {

const std::vector<FractalFormula>& fractalFormulas() {
  static const std::vector<FractalFormula> kFormulas = {
      {"mandelbox", "the Mandelbox at scale 2: box fold, sphere fold, scale, add the point",
       "Tom Lowe (Tglad), fractalforums.com, 2010",
       "{iterations: 16, box_bound: 6, estimate: linear, steps: [{box_fold: {limit: 1}}, "
       "{sphere_fold: {min_radius: 0.5, fixed_radius: 1}}, {scale: {factor: 2}}, {add_c: {}}]}"},
      {"mandelbox_negative",
       "the Mandelbox at scale -2: a cube whose faces break into rings, bars and cages",
       "Tom Lowe (Tglad), fractalforums.com, 2010 (negative scales are his own first forms)",
       "{iterations: 16, box_bound: 4, estimate: linear, steps: [{box_fold: {limit: 1}}, "
       "{sphere_fold: {min_radius: 0.5, fixed_radius: 1}}, {scale: {factor: -2}}, "
       "{add_c: {}}]}"},
      {"amazing_box",
       "the Mandelbox with a rotation in every iteration (Mandelbulber's Amazing Box with "
       "rotation): the cubic symmetry broken into spirals",
       "Tom Lowe (Tglad), 2010; the rotation as in Mandelbulber 2 (Krzysztof Marczak)",
       // The Mandelbox's cube of half-width 6, turned by the rotations: within the sphere about
       // it, of radius 6 sqrt(3) (tests/fractal_bound_test.cpp finds it reaching 10.25).
       "{iterations: 16, bound: 10.4, estimate: linear, steps: [{box_fold: {limit: 1}}, "
       "{sphere_fold: {min_radius: 0.5, fixed_radius: 1}}, {rotate: {angles: [0, 0, 8]}}, "
       "{scale: {factor: 2}}, {add_c: {}}]}"},
      {"menger",
       "the Menger sponge, as the built-in menger: sort the folded components, scale by 3",
       "Karl Menger, 1926; the fold form by Knighty and Syntopia, fractalforums.com, 2010",
       "{iterations: 6, bailout: 1e9, box_bound: 1, estimate: box, "
       "steps: [{menger_fold: {scale: 3}}]}"},
      {"menger_kifs", "the Menger sponge as a kaleidoscopic IFS with a rotation before every fold",
       "Knighty, \"Kaleidoscopic IFS\" thread, fractalforums.com, 2010",
       "{iterations: 8, bailout: 1e9, bound: 2, estimate: box, steps: "
       "[{rotate: {angles: [0, 0, 14]}}, {menger_fold: {scale: 3}}]}"},
      {"sierpinski_tetrahedron",
       "the Sierpinski tetrahedron: three plane folds, scale 2 about a vertex",
       "Mikael Hvidtfeldt Christensen, \"Kaleidoscopic (escape time) IFS\", Syntopia, 2011",
       "{iterations: 14, bailout: 1000, bound: 1.8, estimate: linear, steps: "
       "[{sierpinski_fold: {}}, {scale: {factor: 2, center: [1, 1, 1]}}]}"},
      {"octahedral_kifs",
       "the octahedral kaleidoscopic IFS: abs and octahedral folds, scale 2 about a vertex",
       "Mikael Hvidtfeldt Christensen, \"Kaleidoscopic (escape time) IFS\", Syntopia, 2011",
       "{iterations: 14, bailout: 1000, bound: 1.2, estimate: linear, steps: "
       "[{abs_fold: {}}, {octahedral_fold: {}}, {scale: {factor: 2, center: [1, 0, 0]}}]}"},
      {"icosahedral_kifs",
       "the icosahedral kaleidoscopic IFS: folds across the planes of the icosahedron's "
       "symmetry group, scale 2 about a vertex",
       "Knighty and Mikael Hvidtfeldt Christensen, \"Kaleidoscopic IFS\", fractalforums.com, 2010",
       // n1 = (-phi, phi - 1, 1) and n2 = (1, -phi, phi + 1), phi the golden ratio: the
       // reflections are where dot(z, n) > 0, so the normals here are the negated ones.
       "{iterations: 14, bailout: 1000, bound: 1.3, estimate: linear, steps: ["
       "{abs_fold: {}}, {plane_fold: {normal: [1.618034, -0.618034, -1]}}, "
       "{plane_fold: {normal: [-1, 1.618034, -2.618034]}}, {abs_fold: {}}, "
       "{plane_fold: {normal: [1.618034, -0.618034, -1]}}, "
       "{plane_fold: {normal: [-1, 1.618034, -2.618034]}}, {abs_fold: {}}, "
       "{scale: {factor: 2, center: [0.850651, 0.525731, 0]}}]}"},
      {"pseudo_kleinian",
       "Knighty's pseudo-Kleinian: a box fold and a sphere inversion, an endless cave of "
       "Kleinian-group-like bubbles (no bound: place the camera inside)",
       "Knighty, \"Pseudo Kleinian\", fractalforums.com, 2011 (Fragmentarium's "
       "PseudoKleinian.frag)",
       "{iterations: 10, bailout: 1e9, size: 0.92784, estimate: kleinian, factor: 0.8, steps: ["
       "{box_fold: {limit: [0.92436, 0.90756, 0.92436]}}, "
       "{sphere_fold: {min_radius: 0.0316228, fixed_radius: 1}}]}"},
      {"apollonian",
       "an Apollonian-gasket-like packing of spheres: fold into a cube of period 2, invert "
       "in a sphere (endless in every direction)",
       "Inigo Quilez, \"Apollonian\" (Shadertoy 4ds3zn, 2013), after Paul Nylander",
       "{iterations: 8, bailout: 1e9, estimate: plane, factor: 0.25, steps: ["
       "{mod_fold: {period: 2}}, {invert: {radius: 1.1}}]}"},
      {"mandelbulb", "the Mandelbulb at power 8, as the built-in mandelbulb",
       "Daniel White and Paul Nylander, 2009",
       "{iterations: 12, bailout: 4, bound: 1.5, estimate: log, steps: ["
       "{mandelbulb: {power: 8}}, {add_c: {}}]}"},
      {"mandelbulb_morph",
       "a Mandelbulb whose power changes as the orbit goes: 2 for two iterations, then 8",
       "Mandelbulber 2's hybrid mode (Krzysztof Marczak) applied to White and Nylander's bulb",
       "{iterations: 12, bailout: 4, bound: 2, estimate: log, steps: ["
       "{mandelbulb: {power: 2}, iterations: [1, 2]}, {mandelbulb: {power: 8}, "
       "iterations: [3, 1000]}, {add_c: {}}]}"},
      {"juliabulb", "the Julia set of the power-8 Mandelbulb: z^8 + c for a fixed c",
       "Daniel White and Paul Nylander, 2009; Julia form as in Mandelbulber 2",
       "{iterations: 12, bailout: 4, bound: 1.6, estimate: log, steps: ["
       "{mandelbulb: {power: 8}}, {julia_c: {c: [0.45, 0.5, -0.35]}}]}"},
      {"quaternion_julia", "the quaternion Julia set z^2 + c, as the built-in julia (slice w = 0)",
       "Alan Norton, 1982; distance estimate by Hart, Sandin and Kauffman, 1989",
       "{iterations: 12, bailout: 4, bound: 1.8, estimate: log, steps: ["
       "{quaternion_square: {}}, {julia_c: {c: [-0.291, -0.399, 0.339, 0.437]}}]}"},
      {"quaternion_mandelbrot",
       "the quaternion Mandelbrot set z^2 + p: the Mandelbrot set spun about its real axis",
       "Alan Norton, 1982; distance estimate by Hart, Sandin and Kauffman, 1989",
       "{iterations: 14, bailout: 4, bound: 2.1, estimate: log, steps: ["
       "{quaternion_square: {}}, {add_c: {}}]}"},
      {"bulbbox", "a hybrid: the Mandelbox, with a power-2 Mandelbulb step in its first iteration",
       "Mandelbulber 2's hybrid mode (Krzysztof Marczak), after Tglad and White-Nylander",
       "{iterations: 16, bound: 10, estimate: linear, steps: [{box_fold: {limit: 1}}, "
       "{sphere_fold: {min_radius: 0.5, fixed_radius: 1}}, {scale: {factor: 2}}, {add_c: {}}, "
       "{mandelbulb: {power: 2}, iterations: [1, 1]}]}"},
      {"menger_mandelbox", "a hybrid: two Menger sponge folds, then Mandelbox iterations",
       "Mandelbulber 2's hybrid mode (Krzysztof Marczak), after Menger and Tglad",
       "{iterations: 12, bound: 8, estimate: linear, factor: 0.5, steps: ["
       "{menger_fold: {scale: 3}, iterations: [1, 2]}, {box_fold: {limit: 1}}, "
       "{sphere_fold: {min_radius: 0.5, fixed_radius: 1}}, {scale: {factor: 2}}, {add_c: {}}]}"},
  };
  return kFormulas;
}

const FractalFormula* findFractalFormula(const std::string& name) {
  for (const auto& f : fractalFormulas())
    if (name == f.name) return &f;
  return nullptr;
}

}  // namespace rm
