// impasto viewport splats: one textured quad per brush splat, in region pixels
// (POST_PIXEL drawing, origin at the region's bottom-left corner).
// The interface is declared in draw/viewport.py (GPUShaderCreateInfo):
//   push constant  vec2  viewport_size   region width, height in pixels
//   in             vec2  position        quad corner, region pixels
//   in             vec2  uv              brush texture coordinate of the corner, [0, 1]^2
//   in             vec4  color_alpha     stroke colour (linear RGB, not premultiplied), splat alpha
//   in             float brush_layer     brush index = layer of the brush texture array
//   out            brush_uv, splat_color_alpha, flat splat_brush_layer

void main()
{
  brush_uv = uv;
  splat_color_alpha = color_alpha;
  splat_brush_layer = brush_layer;
  gl_Position = vec4(position / viewport_size * 2.0 - 1.0, 0.0, 1.0);
}
