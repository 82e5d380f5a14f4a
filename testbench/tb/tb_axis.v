// Self-checking testbench of agr's AXI4-Stream wrappers (`--interface axis`) of the 3D CORDIC
// (both architectures) and of the 2D-CORDIC cascade (`define AGR_NO_ITERS).
//
// Vectors: as tb_cordic.v ($readmemh of +VECTORS=<path>; word 0 the count, then {theta, phi,
// iters, x, y, z} per word, or {theta, phi, x, y, z} with AGR_NO_ITERS). The input stream
// carries theta and phi in s_axis_tdata (each sign-extended to AB bits) and iters in the low
// bits of s_axis_tuser; every output beat must be the next vector's {x, y, z} (each
// sign-extended to WB bits in m_axis_tdata), in order, and exactly count of them; with AGR_ERR
// the low bit of m_axis_tuser the vector's range flag err, held with TDATA.
// Sideband (AGR_TLAST, AGR_UB user bits): each vector goes in with a TLAST and user bits drawn
// from its index, and its result must come out with the same ones.
// Unless +nostall, s_axis_tvalid, m_axis_tready and aclken (AGR_ACLKEN) are pseudo-random (and
// independent); the protocol is checked on both sides: a master's TVALID stays high and its
// payload still until the handshake (the testbench's own input beats obey the same rule), and a
// beat transfers only on an edge with aclken high. AGR_NB (non-blocking: no m_axis_tready) takes
// every output beat; AGR_NO_S_READY (no s_axis_tready) has every offered beat taken. With
// +nostall (valid, ready and aclken always high) the pipelined wrapper must take a beat on every
// clock and give the k-th result AGR_LAT clocks after the k-th input (the core's latency and the
// skid register, if any).
// Ends with `PASS <n> vectors`, or `FAIL ...` and a non-zero exit ($fatal). +trace dumps a VCD.
// Defines (from the package's params.json): AGR_DUT, AGR_A, AGR_AB, AGR_IB, AGR_W, AGR_WB,
// AGR_DEPTH, AGR_LAT, AGR_UB; AGR_ITERATIVE (start/busy/done core: no full-rate check);
// AGR_NO_ITERS; AGR_ERR (the core has the range flag); AGR_S_TUSER, AGR_M_TUSER (the wrapper
// has s_axis_tuser, m_axis_tuser); AGR_TLAST; AGR_ACLKEN; AGR_NB;
// AGR_NO_S_READY.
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
    localparam UB = `AGR_UB;
`ifdef AGR_TLAST
    localparam T = 1;
`else
    localparam T = 0;
`endif
    localparam SUB = IB + UB;
    localparam MUB = E + UB;
    localparam MPW = MB + MUB + T;

`ifdef AGR_S_TUSER
    reg [SUB-1:0] s_user;
`endif
`ifdef AGR_TLAST
    reg s_last;
    wire m_last;
`endif
`ifdef AGR_M_TUSER
    wire [MUB-1:0] m_user;
`endif

    reg [2047:0] path;
    reg [2047:0] trace_file;
    integer count, sent, got, errors, cycles, limit, not_ready;
    integer tin [0:DEPTH-1];
    reg [VW-1:0] e;
    reg [MPW-1:0] want;
    reg [255:0] wide;

    // @agr-common (testbench/tb/tb_common.vh)

    // @agr-axis-common (testbench/tb/tb_axis_common.vh)

    // The wrapper's optional ports, and the output payload the handshake holds still:
    // {TLAST, TUSER, TDATA}, each part there when the wrapper has it.
`ifdef AGR_TLAST
    `define AGR_P_LAST m_last,
    `define AGR_PORT_LAST , .s_axis_tlast(s_last), .m_axis_tlast(m_last)
`else
    `define AGR_P_LAST
    `define AGR_PORT_LAST
`endif
`ifdef AGR_M_TUSER
    `define AGR_P_USER m_user,
    `define AGR_PORT_M_USER , .m_axis_tuser(m_user)
`else
    `define AGR_P_USER
    `define AGR_PORT_M_USER
`endif
`ifdef AGR_S_TUSER
    `define AGR_PORT_S_USER , .s_axis_tuser(s_user)
`else
    `define AGR_PORT_S_USER
`endif
`ifdef AGR_ACLKEN
    `define AGR_PORT_KEN , .aclken(ken)
`else
    `define AGR_PORT_KEN
`endif
`ifdef AGR_NO_S_READY
    `define AGR_PORT_S_READY
    assign s_ready = 1'b1;
`else
    `define AGR_PORT_S_READY , .s_axis_tready(s_ready)
`endif
`ifdef AGR_NB
    `define AGR_PORT_M_READY
`else
    `define AGR_PORT_M_READY , .m_axis_tready(m_ready)
`endif
    assign m_payload = {`AGR_P_LAST `AGR_P_USER m_data};
    `AGR_DUT dut (.aclk(aclk), .aresetn(aresetn), .s_axis_tvalid(s_valid), .s_axis_tdata(s_data),
                  .m_axis_tvalid(m_valid), .m_axis_tdata(m_data) `AGR_PORT_KEN `AGR_PORT_S_READY `AGR_PORT_S_USER
                  `AGR_PORT_LAST `AGR_PORT_M_READY `AGR_PORT_M_USER);

    // The sideband of vector k, drawn from k: TLAST and UB user bits (the low ones of 64).
    function [95:0] side_hash(input integer k);
        reg [31:0] u;
        begin
            u = k;
            side_hash = {u * 32'h9E3779B1, (u + 32'd7) * 32'h85EBCA6B, (u ^ 32'h5BD1E995) * 32'hC2B2AE35};
        end
    endfunction
    function tlast_of(input integer k);
        reg [95:0] h;
        begin
            h = side_hash(k);
            tlast_of = h[13];
        end
    endfunction
    function [63:0] user_of(input integer k);
        reg [95:0] h;
        begin
            h = side_hash(k);
            user_of = h[77:14] & ~(~64'd0 << UB);
        end
    endfunction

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
`ifdef AGR_S_TUSER
            // {user, iters}: the user bits above the iterations.
            wide = user_of(k);
            wide = wide << IB;
`ifndef AGR_NO_ITERS
            wide = wide | e[3*W+E+IB-1:3*W+E];
`endif
            s_user = wide[SUB-1:0];
`endif
`ifdef AGR_TLAST
            s_last = tlast_of(k);
`endif
        end
    endtask

    initial begin
        s_data = {SB{1'b0}};
`ifdef AGR_S_TUSER
        s_user = {SUB{1'b0}};
`endif
`ifdef AGR_TLAST
        s_last = 1'b0;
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
                // {TLAST, user, err, TDATA}, each part there when the wrapper has it.
                wide = tlast_of(got) & (T == 1);
                wide = (wide << UB) | user_of(got);
`ifdef AGR_ERR
                wide = (wide << 1) | e[3*W];
`endif
                wide = (wide << MB) | {sx_w(e[W-1:0]), sx_w(e[2*W-1:W]), sx_w(e[3*W-1:2*W])};
                want = wide[MPW-1:0];
                if (m_payload_at_edge !== want) begin
                    errors = errors + 1;
                    if (errors <= 10)
                        $display("MISMATCH vector %0d: theta=%0d phi=%0d expected {tlast, tuser, tdata} %h got %h",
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
