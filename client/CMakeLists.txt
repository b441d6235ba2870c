# Monitoring clients arrive with the monitoring issue.
