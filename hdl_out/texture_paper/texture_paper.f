// texture_paper.f: the modules of texture_paper, leaves first, as paths relative to this file's folder.
// Inside the package folder: verilator -f texture_paper.f, iverilog -c texture_paper.f.
// From any folder (PKG is the package folder; each module is in the file of its name):
//   verilator -F PKG/texture_paper.f            (-F reads the paths relative to the list)
//   iverilog -y PKG PKG/texture_paper.v
//   yosys -p 'read_verilog PKG/texture_paper.v; hierarchy -libdir PKG -top texture_paper'
texture_paper_bilinear.v
texture_paper_blend.v
texture_paper_clkmux.v
texture_paper.v
