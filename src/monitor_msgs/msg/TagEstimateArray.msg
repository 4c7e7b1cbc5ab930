# All tag estimates known at header.stamp, in header.frame_id (map).
Header header
TagEstimate[] tags
