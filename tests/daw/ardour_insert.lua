-- percussion-detect.lv2 in Ardour 7, headless (ardour7-lua, Dummy backend): the plugin is
-- found on LV2_PATH, inserts on an audio track, announces its latency to Ardour's latency
-- compensation, gives the track a MIDI output, and runs while the transport rolls.
-- Usage: ardour7-lua ardour_insert.lua SESSION_DIR PLUGIN_URI MAX_LATENCY RENDER_MIN RENDER_MAX
-- (the Render latency lies in RENDER_MIN..RENDER_MAX frames: its hops less the onset's place in its hop)
local dir, uri, max_latency = arg[1], arg[2], tonumber(arg[3])
local render_min, render_max = tonumber(arg[4]), tonumber(arg[5])
local function check(cond, what)
  if not cond then print("FAIL: " .. what); os.exit(1) end
  print("ok: " .. what)
end

AudioEngine:set_backend("None (Dummy)", "", "")
check(AudioEngine:current_backend_name() == "Dummy", "Dummy backend")
local s = create_session(dir, "vdrum", 44100)
check(s ~= nil, "session created")

local tracks = Session:new_audio_track(2, 2, nil, 1, "Drums", ARDOUR.PresentationInfo.max_order,
                                       ARDOUR.TrackMode.Normal, true)
local track = tracks:front()
check(track:output():n_ports():n_midi() == 0, "an audio track has no MIDI output before the plugin")
local p = ARDOUR.LuaAPI.new_plugin(Session, uri, ARDOUR.PluginType.LV2, "")
check(not p:isnil(), "Ardour finds " .. uri)
check(track:add_processor_by_index(p, 0, nil, true) == 0, "the plugin inserts on the track")
local insert = p:to_insert()
local plugin = insert:plugin(0)
print("plugin: " .. plugin:name() .. ", " .. plugin:parameter_count() .. " parameters")
check(plugin:parameter_count() >= 30, "all control ports are parameters")
local latency = insert:signal_latency()
check(latency > 0 and latency <= max_latency, "Ardour sees the plugin's latency: " .. latency .. " frames, at most " .. max_latency)
-- Ardour recomputes route latencies on its own thread: give it a moment.
for _ = 1, 40 do
  if track:signal_latency() == latency then break end
  ARDOUR.LuaAPI.usleep(50000)
end
check(track:signal_latency() == latency, "the route's latency is the plugin's (Ardour compensates it)")
check(track:output():n_ports():n_midi() == 1, "the track now carries the plugin's MIDI out")

-- Look-ahead set to Render (for a bounce): Ardour follows the new latency while it runs.
local lookahead = nil
for i = 0, plugin:parameter_count() - 1 do
  local pid = plugin:nth_parameter(i, false)
  if plugin:parameter_is_input(pid) and plugin:parameter_label(pid) == "Look-ahead" then lookahead = i end
end
check(lookahead ~= nil, "the Look-ahead control is a parameter")
check(ARDOUR.LuaAPI.set_processor_param(p, lookahead, 1), "Look-ahead set to Render")
Session:request_roll(ARDOUR.TransportRequestSource.TRS_UI)
local function render_latency_seen()
  local l = insert:signal_latency()
  return l >= render_min and l <= render_max and track:signal_latency() == l
end
for _ = 1, 40 do
  if render_latency_seen() then break end
  ARDOUR.LuaAPI.usleep(50000)
end
local render_latency = insert:signal_latency()
check(render_latency >= render_min and render_latency <= render_max,
      "Ardour sees the Render latency: " .. render_latency .. " frames, " .. render_min .. " to " .. render_max)
check(track:signal_latency() == render_latency, "and compensates it on the route")
Session:request_stop(false, false, ARDOUR.TransportRequestSource.TRS_UI)
ARDOUR.LuaAPI.usleep(300000)
check(ARDOUR.LuaAPI.set_processor_param(p, lookahead, 0), "and back to Live")

-- Roll the transport for a second and a half: the plugin runs in Ardour's process thread.
Session:request_roll(ARDOUR.TransportRequestSource.TRS_UI)
ARDOUR.LuaAPI.usleep(1500000)
check(Session:transport_rolling(), "the transport rolls with the plugin inserted")
local rolled = Session:transport_sample()
Session:request_stop(false, false, ARDOUR.TransportRequestSource.TRS_UI)
ARDOUR.LuaAPI.usleep(300000)
check(rolled > 22050, "audio was processed (" .. rolled .. " samples)")
check(insert:active(), "the plugin is still active")
check(insert:signal_latency() == latency, "back at the Live latency: " .. insert:signal_latency() .. " frames")
Session:save_state("", false, false, false, false, false)
close_session()
print("PASS")
