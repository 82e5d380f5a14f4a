    // The stream side the AXI4-Stream testbenches share (testbench/tb/tb_axis_common.vh,
    // spliced in where each testbench marks it): the random stalls of both streams, the
    // wrapper's state after reset, and the rule that an output beat waiting for its handshake
    // stays valid with the same payload; the start of a run and the inputs after each clock.
    // The testbench gives the widths of s_axis_tdata (SB), m_axis_tdata (MB) and of the
    // output payload (MPW: every output signal the handshake holds still, TDATA with TLAST or
    // TUSER, which it assigns to m_payload), and aclk's default period (ACLK_PS).
    // AGR_ACLKEN: the testbench drives the wrapper's aclken (`ken`) at random unless +nostall,
    // and a beat transfers only on an edge with it high. AGR_NB: the wrapper has no
    // m_axis_tready, and every output beat is taken.
    reg aclk;
    reg ken;
    reg ken_at_edge;
    reg aresetn;
    reg s_valid;
    wire s_ready;
    reg [SB-1:0] s_data;
    wire m_valid;
    reg m_ready;
    wire [MB-1:0] m_data;
    wire [MPW-1:0] m_payload;
    reg last_m_wait;
    reg s_ready_at_edge, m_valid_at_edge;
    // The output payload as the last rising edge saw it, and as it was one edge before.
    reg [MPW-1:0] m_payload_at_edge;
    reg [MPW-1:0] last_m;

    // aclk: a period of +aclk_ps=<ps> picoseconds (default ACLK_PS), from 1 ns on.
    integer aclk_ps;
    initial begin
        aclk = 1'b0;
        if (!$value$plusargs("aclk_ps=%d", aclk_ps)) aclk_ps = ACLK_PS;
        #1;
        forever #(aclk_ps / 2000.0) aclk = ~aclk;
    end

    // Whether the testbench offers an input beat on this clock (always with +nostall).
    function agr_axis_offer(input unused);
        agr_axis_offer = stall ? (lfsr[2:0] != 3'd0) : 1'b1;
    endfunction

    // Whether the testbench takes an output beat on this clock (always with +nostall).
    function agr_axis_take(input unused);
`ifdef AGR_NB
        agr_axis_take = 1'b1;
`else
        agr_axis_take = stall ? (lfsr[12:10] != 3'd0 && lfsr[20:19] != 2'd0) : 1'b1;
`endif
    endfunction

    // Whether aclken is high on the next clock (always without AGR_ACLKEN, or with +nostall).
    function agr_axis_ken(input unused);
`ifdef AGR_ACLKEN
        agr_axis_ken = stall ? (lfsr[27:25] != 3'd0) : 1'b1;
`else
        agr_axis_ken = 1'b1;
`endif
    endfunction

    // Whether the last rising edge took an input beat (of the vectors from `next_in` on), and
    // whether it gave an output beat.
    function agr_axis_took(input integer next_in);
        agr_axis_took = next_in < count && s_valid && s_ready_at_edge && ken_at_edge;
    endfunction
    function agr_axis_gave(input unused);
        agr_axis_gave = m_valid_at_edge && m_ready && ken_at_edge;
    endfunction

    // Out of reset the wrapper takes input and gives no output.
    task agr_axis_after_reset;
        if (s_ready !== 1'b1 || m_valid !== 1'b0) begin
            $display("FAIL after reset: s_axis_tready %b (expected 1), m_axis_tvalid %b (expected 0)", s_ready, m_valid);
            $fatal(1);
        end
    endtask

    // Reset held for three clocks, then released; the wrapper's state checked after it.
    task agr_axis_release;
        begin
            repeat (3) @(posedge aclk);
            #1 aresetn = 1'b1;
            #1;
            agr_axis_after_reset;
        end
    endtask

    // An output beat that waited for its handshake on the last clock is still offered: valid,
    // with the same payload (`what` names the payload's signals).
    task agr_axis_check_held(input integer beat, input [8*40-1:0] what);
        if (last_m_wait && !(m_valid === 1'b1 && m_payload === last_m)) begin
            errors = errors + 1;
            if (errors <= 10)
                $display("MISMATCH m_axis_tvalid fell or %0s changed before the handshake (output %0d)", what, beat);
        end
    endtask

    // The start of a run: in reset with no beat offered or taken, no results yet, then as
    // every testbench starts (agr_begin).
    task agr_axis_begin;
        begin
            aresetn = 1'b0;
            s_valid = 1'b0;
            m_ready = 1'b0;
            ken = 1'b1;
            got = 0;
            last_m_wait = 1'b0;
            agr_begin;
        end
    endtask

    // The inputs for the next clock: a beat that was not taken stays (valid and data); while
    // vectors remain from `next` on, a new one (the testbench's `present(next)`) is offered at
    // random; the output is taken at random.
    task agr_axis_drive(input integer next_in);
        begin
            agr_lfsr_step;
            if (next_in < count) begin
                if (!s_valid || agr_axis_took(next_in)) begin
                    present(next_in);
                    s_valid = agr_axis_offer(1'b0);
                end
            end else begin
                s_valid = 1'b0;
            end
            m_ready = agr_axis_take(1'b0);
            ken = agr_axis_ken(1'b0);
        end
    endtask

    // The handshake signals and the payload as the rising edge saw them.
    always @(posedge aclk) begin
        s_ready_at_edge <= s_ready;
        m_valid_at_edge <= m_valid;
        ken_at_edge <= ken;
        m_payload_at_edge <= m_payload;
        last_m_wait <= m_valid && !(m_ready && ken) && aresetn;
        last_m <= m_payload;
    end
