# antiswing-topic, the topic tools (schema: antiswing::topic::TopicToolConfig, docs/tools.md).
# Every key is also a flag (--wait, --timeout, --answer-timeout, --window).
discovery_s: 1.5      # s, topic list: time to collect the built-in topics; echo/hz/delay: to find a publisher
timeout_s: 5.0        # s, echo/hz/delay/safety: no sample for this long -> exit 1 with the reason
answer_s: 5.0         # s, arm/disarm/kill/reset and push/wind/clasp/unclasp: time for a subscriber and an answer
window: 100           # samples in the hz/delay statistics window
report_period_s: 1.0  # s, hz/delay: one statistics line per period
