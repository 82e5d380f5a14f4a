// texture_paper_reduced.f: the modules of texture_paper_reduced, leaves first, as paths relative to this file's folder.
// Inside the package folder: verilator -f texture_paper_reduced.f, iverilog -c texture_paper_reduced.f.
// From any folder (PKG is the package folder; each module is in the file of its name):
//   verilator -F PKG/texture_paper_reduced.f            (-F reads the paths relative to the list)
//   iverilog -y PKG PKG/texture_paper_reduced.v
//   yosys -p 'read_verilog PKG/texture_paper_reduced.v; hierarchy -libdir PKG -top texture_paper_reduced'
texture_paper_reduced_bilinear.v
texture_paper_reduced_blend.v
texture_paper_reduced_clkmux.v
texture_paper_reduced.v
