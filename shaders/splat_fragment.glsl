// impasto viewport splats: brush alpha x splat alpha, written premultiplied for
// ALPHA_PREMULT blending (splats are drawn back to front).
// The interface is declared in draw/viewport.py (GPUShaderCreateInfo):
//   sampler  sampler2DArray brushes          one brush alpha texture per layer (red channel)
//   in       brush_uv, splat_color_alpha, flat splat_brush_layer
//   out      vec4 fragment_color

void main()
{
  float alpha = texture(brushes, vec3(brush_uv, splat_brush_layer)).r * splat_color_alpha.a;
  fragment_color = vec4(splat_color_alpha.rgb * alpha, alpha);
}
