// Self-checking testbench of agr's AXI4-Stream wrappers (`--interface axis`) of the 3D CORDIC
// (both architectures) and of the 2D-CORDIC cascade (`define AGR_NO_ITERS).
//
// Vectors: as tb_cordic.v ($readmemh of +VECTORS=<path>; word 0 the count, then {theta, phi,
// iters, x, y, z} per word, or {theta, phi, x, y, z} with AGR_NO_ITERS). The input stream
// carries theta and phi in s_axis_tdata (each sign-extended to AB bits) and iters in
// s_axis_tuser; every output beat must be the next vector's {x, y, z} (each sign-extended to
// WB bits in m_axis_tdata), in order, and exactly count of them; with AGR_ERR its
// m_axis_tuser the vector's range flag err, held with TDATA.
// Unless +nostall, s_axis_tvalid and m_axis_tready are pseudo-random (and independent); the
// protocol is checked on both sides: a master's TVALID stays high and its TDATA still until
// the handshake (the testbench's own input beats obey the same rule). With +nostall (valid and
// ready always high) the pipelined wrapper must take a beat on every clock and give the k-th
// result AGR_LAT clocks after the k-th input (the core's latency and the skid register).
// Ends with `PASS <n> vectors`, or `FAIL ...` and a non-zero exit ($fatal). +trace dumps a VCD.
// Defines (from the package's params.json): AGR_DUT, AGR_A, AGR_AB, AGR_IB, AGR_W, AGR_WB,
// AGR_DEPTH, AGR_LAT; AGR_ITERATIVE (start/busy/done core: no full-rate check); AGR_NO_ITERS;
// AGR_ERR (the core has the range flag).
`timescale 1ns / 1ps
`default_nettype none
module tb;
    // @agr-cordic-word (testbench/tb/tb_cordic_word.vh)
    localparam AB = `AGR_AB;
    localparam WB = `AGR_WB;
    localparam LAT = `AGR_LAT;
    localparam ACLK_PS = 10000;
    localparam SB = 2 * AB;
    localparam MB = 3 * WB;
    localparam MPW = MB + E;

`ifndef AGR_NO_ITERS
    reg [IB-1:0] s_user;
`endif

    reg [2047:0] path;
    reg [2047:0] trace_file;
    integer count, sent, got, errors, cycles, limit, not_ready;
    integer tin [0:DEPTH-1];
    reg [VW-1:0] e;
    reg [MPW-1:0] want;

    // @agr-common (testbench/tb/tb_common.vh)

    // @agr-axis-common (testbench/tb/tb_axis_common.vh)

`ifdef AGR_ERR
    wire m_user;
    `define AGR_TUSER_PORT , .m_axis_tuser(m_user)
    assign m_payload = {m_user, m_data};
`else
    `define AGR_TUSER_PORT
    assign m_payload = m_data;
`endif
`ifdef AGR_NO_ITERS
    `AGR_DUT dut (.aclk(aclk), .aresetn(aresetn), .s_axis_tvalid(s_valid), .s_axis_tready(s_ready), .s_axis_tdata(s_data),
                  .m_axis_tvalid(m_valid), .m_axis_tready(m_ready), .m_axis_tdata(m_data) `AGR_TUSER_PORT);
`else
    `AGR_DUT dut (.aclk(aclk), .aresetn(aresetn), .s_axis_tvalid(s_valid), .s_axis_tready(s_ready), .s_axis_tdata(s_data),
                  .s_axis_tuser(s_user), .m_axis_tvalid(m_valid), .m_axis_tready(m_ready), .m_axis_tdata(m_data) `AGR_TUSER_PORT);
`endif

    // Sign-extend a W-bit field to WB bits, an A-bit one to AB bits.
    function [WB-1:0] sx_w(input [W-1:0] v);
        sx_w = {{(WB - W){v[W-1]}}, v};
    endfunction
    function [AB-1:0] sx_a(input [A-1:0] v);
        sx_a = {{(AB - A){v[A-1]}}, v};
    endfunction

    // Present vector k on the input stream.
    task present(input integer k);
        begin
            e = mem[k + 1];
            s_data = {sx_a(e[VW-A-1:VW-2*A]), sx_a(e[VW-1:VW-A])};
`ifndef AGR_NO_ITERS
            s_user = e[3*W+E+IB-1:3*W+E];
`endif
        end
    endtask

    initial begin
        s_data = {SB{1'b0}};
`ifndef AGR_NO_ITERS
        s_user = {IB{1'b0}};
`endif
        sent = 0;
        not_ready = 0;
        agr_axis_begin;
        limit = 16 * (count + LAT) * (LAT + 2) + 100;
        agr_axis_release;
    end

    // The falling edge looks at what the rising edge before took and gave, then sets the
    // inputs for the next one.
    always @(negedge aclk) begin
        if (aresetn) begin
            cycles = cycles + 1;
            // What the last rising edge did (the handshakes were decided before it).
            if (agr_axis_took(sent)) begin
                tin[sent] = cycles;
                sent = sent + 1;
            end
            if (agr_axis_gave(1'b0)) begin
                e = mem[got + 1];
`ifdef AGR_ERR
                want = {e[3*W], sx_w(e[W-1:0]), sx_w(e[2*W-1:W]), sx_w(e[3*W-1:2*W])};
`else
                want = {sx_w(e[W-1:0]), sx_w(e[2*W-1:W]), sx_w(e[3*W-1:2*W])};
`endif
                if (m_payload_at_edge !== want) begin
                    errors = errors + 1;
                    if (errors <= 10)
                        $display("MISMATCH vector %0d: theta=%0d phi=%0d expected {tuser, tdata} %h got %h",
                            got, $signed(e[VW-1:VW-A]), $signed(e[VW-A-1:VW-2*A]), want, m_payload_at_edge);
                end
                if (!stall && cycles - tin[got] != LAT) begin
`ifndef AGR_ITERATIVE
                    errors = errors + 1;
                    if (errors <= 10)
                        $display("MISMATCH vector %0d left %0d clocks after it entered (expected %0d)", got, cycles - tin[got], LAT);
`endif
                end
                got = got + 1;
            end
            // The protocol: a beat waiting for ready stays valid with the same data.
            agr_axis_check_held(got, "m_axis_tdata");
            agr_end(got, count, errors, cycles, limit);
            agr_axis_drive(sent);
            // Full rate: with nothing stalled the pipelined wrapper is ready on every clock.
`ifndef AGR_ITERATIVE
            if (!stall && sent < count && !s_ready) begin
                not_ready = not_ready + 1;
                errors = errors + 1;
                if (not_ready <= 3)
                    $display("MISMATCH s_axis_tready low at clock %0d with the output stream ready", cycles);
            end
`endif
        end
    end
endmodule
`default_nettype wire
