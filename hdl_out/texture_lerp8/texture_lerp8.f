// texture_lerp8.f: the modules of texture_lerp8, leaves first, as paths relative to this file's folder.
// Inside the package folder: verilator -f texture_lerp8.f, iverilog -c texture_lerp8.f.
// From any folder (PKG is the package folder; each module is in the file of its name):
//   verilator -F PKG/texture_lerp8.f            (-F reads the paths relative to the list)
//   iverilog -y PKG PKG/texture_lerp8.v
//   yosys -p 'read_verilog PKG/texture_lerp8.v; hierarchy -libdir PKG -top texture_lerp8'
texture_lerp8_bilinear.v
texture_lerp8_blend.v
texture_lerp8_clkmux.v
texture_lerp8.v
