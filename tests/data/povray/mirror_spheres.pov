// POV-Ray 3.7 twin of mirror_spheres.json, the independent reference for glint's trace backend.
// OpenGL terms map one to one onto POV-Ray's finish: pigment = GL diffuse, finish ambient 1 with
// ambient_light = GL global ambient (GL ambient = diffuse here), diffuse 1, phong = GL specular
// with phong_size = shininess (GL's Phong reflection model: both multiply by the light colour),
// reflection = GL reflective. POV-Ray is left-handed: z is negated. Rendered with
//   povray mirror_spheres.pov +W200 +H150 -A -D +FN8 File_Gamma=1.0 +Omirror_spheres_povray.png
// (no anti-aliasing: one ray through each pixel centre, as glint's trace with 1 sample).
#version 3.7;
global_settings { assumed_gamma 1.0 ambient_light rgb <0.2, 0.2, 0.2> max_trace_level 6 adc_bailout 1/512 }
background { rgb <0.1, 0.15, 0.3> }
camera {
  perspective
  location <0, 2, -6>
  up y
  right x * 200 / 150
  angle 2 * degrees(atan(200 / 150 * tan(radians(20))))
  look_at <0, 0.6, 0>
}
light_source { <-3, 5, -4> color rgb <0.7, 0.7, 0.7> }
sphere { <-1, 0.7, -0.5>, 0.7
  pigment { rgb <0.7, 0.15, 0.15> }
  finish { ambient 1 diffuse 1 phong 0.3 phong_size 30 }
}
sphere { <1, 0.9, 0.5>, 0.9
  pigment { rgb <0.1, 0.1, 0.1> }
  finish { ambient 1 diffuse 1 phong 0.3 phong_size 60 reflection { 0.75 } }
}
polygon { 5, <-20, 0, -20>, <20, 0, -20>, <20, 0, 20>, <-20, 0, 20>, <-20, 0, -20>
  pigment { rgb <0.3, 0.5, 0.3> }
  finish { ambient 1 diffuse 1 }
}
